"""File readers and writers (the only place where file formats and edge units live)."""
from reachlab.io._text import FileFormatWarning
from reachlab.io.mot import MotionFile, read_mot
from reachlab.io.sensor_format import FORMAT_VERSION, OPTIONAL_SENSORS, REQUIRED_SENSORS
from reachlab.io.sensor_trial import SensorTrial, read_sensor_trial, write_sensor_trial
from reachlab.io.subjects import SUBJECT_COLUMNS, lookup_subject, read_subjects, write_subjects
from reachlab.vocabulary import TARGETS

__all__ = [
    "FORMAT_VERSION",
    "OPTIONAL_SENSORS",
    "REQUIRED_SENSORS",
    "SUBJECT_COLUMNS",
    "TARGETS",
    "FileFormatWarning",
    "MotionFile",
    "SensorTrial",
    "lookup_subject",
    "read_mot",
    "read_sensor_trial",
    "read_subjects",
    "write_sensor_trial",
    "write_subjects",
]
