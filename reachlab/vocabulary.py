"""The shared vocabulary: targets, degrees of freedom, strategies, metric names and their labels.

Every module that needs one of these names imports it from here; nothing else defines them.
Names are plain strings (they appear as-is in files, tables and on the command line); labels are
what a reader sees in tables, figures and console output.

Units
-----
Metric names carry their unit as a suffix (``_mm``, ``_J``, ``_J2``, ``_m2``, ``_s``, ``_m_s``).
"""
from __future__ import annotations

from types import MappingProxyType

# -- targets ---------------------------------------------------------------------------------------
#: the paper's three targets, in the order of its tables
TARGETS: tuple[str, ...] = ("high", "middle", "low")
#: where a target lies: ``protocol`` (the right hand in the protocol posture) or ``midsagittal``
#: (that point projected to y = 0)
TARGET_PLANES: tuple[str, ...] = ("protocol", "midsagittal")

# -- the body ---------------------------------------------------------------------------------------
#: the hand landmarks an end effector may be (``[ingest] end_effector``, the body model)
END_EFFECTORS: tuple[str, ...] = ("r_fingertip", "r_met3", "r_wrist_jc")
#: de Leva's male and female tables, or both weighted 7:8 as the paper's cohort (``mixed``)
SEXES: tuple[str, ...] = ("male", "female", "mixed")
#: the packaged marker sets (``reachlab/data/<name>.toml``, :mod:`reachlab.kinematics.markerset`)
MARKER_SETS: tuple[str, ...] = ("plug-in-gait",)

# -- degrees of freedom (docs/CONTRACTS.md) ----------------------------------------------------------
JOINTS: tuple[str, ...] = (
    "ankle", "knee", "hip", "lumbar", "thoracic", "cervical",
    "r_shoulder", "r_elbow", "r_wrist", "l_shoulder", "l_elbow", "l_wrist",
)
#: flexion/extension, ab/adduction, internal/external rotation (the ISB order)
AXES: tuple[str, ...] = ("flex", "abd", "rot")
#: the 36 DoF, joint by joint, ``<joint>_<axis>``
DOF_NAMES: tuple[str, ...] = tuple(f"{j}_{a}" for j in JOINTS for a in AXES)
N_DOF = len(DOF_NAMES)

# -- strategies -------------------------------------------------------------------------------------
#: the paper's four strategies → the physiological cost terms each adds to the final hand error
STRATEGY_TERMS = MappingProxyType({"error": (), "power": ("power",), "com": ("com",),
                                   "power+com": ("power", "com")})
PAPER_STRATEGIES: tuple[str, ...] = tuple(STRATEGY_TERMS)
#: the minimum-jerk hand path (Flash & Hogan; closed form, optimises nothing): a reference motion,
#: not a cost (``--reference-motion min-jerk``); ``jerk`` alone is the hand-jerk cost term
MIN_JERK = "min-jerk"
#: the reference motions shown beside the optimised strategies (their rows hold hand quantities only)
REFERENCE_MOTIONS: tuple[str, ...] = (MIN_JERK,)
#: key of the experimental data beside the strategies (figure styles, legends)
EXPERIMENT = "experiment"
STRATEGY_LABELS = MappingProxyType({
    EXPERIMENT: "Experiment", "error": "min Error", "power": "min Power", "com": "min COM",
    "power+com": "min Power+COM", MIN_JERK: "min Jerk",
})
#: cost term (``reachlab.simulation.costs`` names, ``reachlab fit --terms``) → label in figures and tables
TERM_LABELS = MappingProxyType({
    "power": "Power", "torque": "Torque", "torque_change": "Torque change", "jerk": "Hand jerk",
    "com": "Final COM", "com_integral": "COM (integral)",
})
#: one- or two-letter abbreviations (claims evidence)
STRATEGY_ABBREVIATIONS = MappingProxyType({"error": "E", "power": "P", "com": "C", "power+com": "P+C"})

# -- metrics ----------------------------------------------------------------------------------------
#: per-movement metrics, the same for trials and simulations (``reachlab.signals.metrics``)
METRIC_NAMES: tuple[str, ...] = (
    "movement_time_s", "final_error_mm", "total_power_sq_J2", "final_com_sq_m2",
    "com_ap_mm", "com_ml_mm", "total_energy_J", "peak_hand_speed_m_s",
)
#: the quantities the paper tests against its experiment (Tables 3 and 4)
PAPER_METRICS: tuple[str, ...] = ("com_ap_mm", "com_ml_mm", "total_energy_J")
#: every simulated quantity of Tables 2–4
TABLE_METRICS: tuple[str, ...] = ("total_power_sq_J2", "final_com_sq_m2", *PAPER_METRICS)
#: metric → label with unit (console output, figures)
METRIC_LABELS = MappingProxyType({
    "com_ap_mm": "final COM AP (mm)", "com_ml_mm": "final COM ML (mm)", "total_energy_J": "total energy (J)",
})
#: metric → the row heading of the paper's Tables 3 and 4
MEASURE_LABELS = MappingProxyType({
    "com_ap_mm": "Anterior-posterior", "com_ml_mm": "Mediolateral", "total_energy_J": "Total energy",
})
#: per-trial force-plate checks (``reachlab.ingest.plates``): bottom-up vs top-down ankle moment, COP vs COM;
#: trials-table columns beside METRIC_NAMES (NaN for a trial without plates), not movement metrics
FORCE_PLATE_METRICS: tuple[str, ...] = ("ankle_moment_rmse_Nm", "ankle_moment_r", "cop_com_rmse_mm")
#: force-plate metric → label with unit
FORCE_PLATE_LABELS = MappingProxyType({
    "ankle_moment_rmse_Nm": "ankle moment RMSE, plates vs model (N·m)",
    "ankle_moment_r": "ankle flexion moment r, plates vs model",
    "cop_com_rmse_mm": "COP–COM horizontal RMS distance (mm)",
})

# -- report labels ----------------------------------------------------------------------------------
#: table column → header with unit, as printed in the PDF report (columns not listed get a header
#: made from their name and unit suffix, :data:`UNIT_SUFFIX_LABELS`)
COLUMN_LABELS = MappingProxyType({
    "target": "Target", "cost": "Strategy", "strategy": "Strategy", "formulation": "Formulation",
    "target_plane": "Target plane", "metric": "Quantity", "measure": "Measure", "term": "Cost term",
    "check": "Check", "message": "Message", "curve": "Curve", "subject": "Subject",
    "total_power_sq_J2": "Total power² (J²)", "final_com_sq_m2": "Final COM² (m²)", "cpu_s": "CPU time (s)",
    "iterations": "Iterations", "final_error_mm": "Final error (mm)", "converged": "Converged",
    "paper_total_power_sq_J2": "Paper: total power² (J²)", "paper_final_com_sq_m2": "Paper: final COM² (m²)",
    "paper_cpu_s": "Paper: CPU time (s)", "com_ap_mm": "Final COM AP (mm)", "com_ml_mm": "Final COM ML (mm)",
    "total_energy_J": "Total energy (J)", "movement_time_s": "Movement time (s)",
    "peak_hand_speed_m_s": "Peak hand speed (m/s)", "n_starts": "Starts", "value_start0": "Start 0",
    "min": "Min", "max": "Max", "max_abs_dev": "Max |Δ|", "rel_dev": "Relative deviation",
    "within": "Within tolerance", "n_not_converged": "Not converged", "n_missing": "Missing",
    "lambda0_used": "λ₀ used", "lambda0_used_all": "λ₀ used (all)", "lambda0_rule": "λ₀ by the rule 1/J",
    "J_min_error": "J at min Error", "lambda0_J_min_error": "λ₀·J at min Error", "rmse": "RMSE", "nrmse": "NRMSE",
    "r": "r", "n": "n", "t": "t", "p": "p", "p_adj": "p (adjusted)", "ref_mean": "Reference mean",
    "ref_sem": "Reference SEM", "printed_marker": "Printed marker", "recomputed_marker": "Recomputed marker",
    "weighted_cost": "Weighted cost",
})
#: unit suffix of a column or metric name → the unit as printed
UNIT_SUFFIX_LABELS = MappingProxyType({
    "_mm": "mm", "_m": "m", "_m2": "m²", "_J": "J", "_J2": "J²", "_s": "s", "_m_s": "m/s", "_W": "W",
    "_Nm": "N·m", "_kg": "kg", "_rad": "rad", "_deg": "deg", "_hz": "Hz",
})
#: multiple-comparison correction (``reachlab compare --correction``) → how the report names it
CORRECTION_LABELS = MappingProxyType({
    "none": "none (uncorrected p values)", "holm": "Holm–Bonferroni within each family (Table 3, Table 4)",
    "fdr": "Benjamini–Hochberg FDR within each family (Table 3, Table 4)",
})
