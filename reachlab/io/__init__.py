"""File readers and writers (the only place where file formats and edge units live)."""
from reachlab.io._text import FileFormatWarning
from reachlab.io.c3d import C3DFile, read_c3d
from reachlab.io.force_plates import ForcePlate, plates_from_frame, plates_to_frame, read_grf_mot, write_grf_mot
from reachlab.io.formats import FORMATS, read_any, sniff_format
from reachlab.io.mot import MotionFile, read_mot
from reachlab.io.opensim_write import write_mot, write_sto
from reachlab.io.sensor_format import FORMAT_VERSION, OPTIONAL_SENSORS, REQUIRED_SENSORS
from reachlab.io.sensor_trial import SensorTrial, read_sensor_trial, write_sensor_trial
from reachlab.io.sto import OrientationFile, read_orientations_sto
from reachlab.io.subjects import SUBJECT_COLUMNS, lookup_subject, read_subjects, write_subjects
from reachlab.io.trc import TRCFile, markers_to_frame, read_trc, write_trc
from reachlab.vocabulary import TARGETS

__all__ = [
    "FORMATS",
    "FORMAT_VERSION",
    "OPTIONAL_SENSORS",
    "REQUIRED_SENSORS",
    "SUBJECT_COLUMNS",
    "TARGETS",
    "C3DFile",
    "FileFormatWarning",
    "ForcePlate",
    "MotionFile",
    "OrientationFile",
    "SensorTrial",
    "TRCFile",
    "lookup_subject",
    "markers_to_frame",
    "plates_from_frame",
    "plates_to_frame",
    "read_any",
    "read_c3d",
    "read_grf_mot",
    "write_grf_mot",
    "read_mot",
    "read_orientations_sto",
    "read_sensor_trial",
    "read_subjects",
    "read_trc",
    "sniff_format",
    "write_mot",
    "write_sensor_trial",
    "write_sto",
    "write_subjects",
    "write_trc",
]
