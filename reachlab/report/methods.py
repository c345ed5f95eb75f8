"""The Methods summary, generated from the configuration actually used.

Nothing numeric is hard-coded: every value printed comes from the configuration dict.  Its
top-level keys are grouped by topic (model, anthropometrics, filtering, costs, λ₀, optimiser
and tolerances, targets); keys matching no topic are listed under "Other settings".  Under
:data:`SETTINGS_KEY` it holds ``{stage: {key: value}}``: the settings of the run, listed per stage
with the unit and the one-line doc of their declaration (:mod:`reachlab.settings`).

Units
-----
As the configuration keys say (e.g. ``window_s`` s, ``mass_kg`` kg).
"""
from __future__ import annotations

from reachlab.body.geometry import SEGMENTS
from reachlab.errors import ParameterError
from reachlab.figures.strategy_style import strategy_label
from reachlab.report.provenance import flatten
from reachlab.settings import STAGES
from reachlab.vocabulary import N_DOF

#: key of the configuration dict holding the run's declared settings, ``{stage: {key: value}}``
SETTINGS_KEY = "settings"

#: topic title -> key fragments (case-insensitive) that select top-level configuration keys.
TOPICS = {
    "Body model": ("model", "body", "end_effector", "gravity", "dynamics"),
    "Anthropometrics": ("subject", "anthropometr", "mass", "height", "stature", "sex"),
    "Signal filtering": ("filter", "smooth", "savgol", "savitzky", "window", "order"),
    "Cost functions": ("cost", "strateg", "criteri"),
    "Adaptive weights (λ₀)": ("lambda", "weight"),
    "Optimisation and tolerances": ("optim", "solver", "toler", "tol", "iter", "controller", "polynomial",
                                    "formulation"),
    "Targets and movement times": ("target", "duration", "time"),
    "Statistics": ("stat", "alpha", "correction", "reference"),
}
INTRO = ("Each strategy minimises its cost over the parameters of the polynomial joint-angle "
         "controller; joint moments, joint power, the whole-body centre of mass and the end-effector "
         "position follow from inverse dynamics and forward kinematics of the {n_seg}-segment, {n_dof}-DoF "
         "body (paper Figure 1). The settings below are those of this run, read from its configuration.")


UNIQUENESS = ("Uniqueness: every simulation reports the flat directions of the reduced Hessian of its cost at its "
              "answer (n_flat; unique when there are none). A non-unique answer — min Error and min COM leave part "
              "of the posture free — depends on the optimiser's start: Table 2 lists its start-dependent quantities "
              "and Tables 3–4 mark them ‡. Tie-break of this run: {tie_break}.")
TIE_BREAKS = {
    "none": "none (the unmodified problem: non-unique answers are reported as found)",
    "nearest_start": ("nearest_start — a non-unique constrained optimum is replaced by the minimiser of the same cost "
                      "(within the solver's tolerance of its value) nearest the paper's start parameters, the same "
                      "from every start (the default, chosen by measuring the spread over starts: README)"),
    "least_power": ("least_power — a non-unique constrained optimum is replaced by the minimiser of the same cost "
                    "(within the solver's tolerance of its value) with the least total power squared"),
}


def _uniqueness_sentence(config: dict) -> str | None:
    sim = config.get(SETTINGS_KEY, {}).get("simulate", {}) if isinstance(config.get(SETTINGS_KEY), dict) else {}
    tb = sim.get("tie_break") if isinstance(sim, dict) else None
    return None if tb is None else UNIQUENESS.format(tie_break=TIE_BREAKS.get(str(tb), str(tb)))


def _topic(key: str) -> str:
    """The topic whose longest matching fragment is longest (``polynomial_order`` → optimisation)."""
    low = key.lower()
    best = max(((max((len(f) for f in frags if f in low), default=0), title) for title, frags in TOPICS.items()),
               key=lambda x: x[0])
    return best[1] if best[0] else "Other settings"


def _costs_sentence(config: dict) -> str | None:
    for key, value in config.items():
        if _topic(key) != "Cost functions":
            continue
        names = list(value) if isinstance(value, (list, tuple, dict)) else [value]
        if names and all(isinstance(n, str) for n in names):
            return "Strategies simulated: " + ", ".join(strategy_label(n) for n in names) + "."
    return None


def methods_blocks(config: dict, /) -> list[tuple[str, str]]:
    """``[(kind, text), ...]`` with kind ``'text'``, ``'heading'`` or ``'item'``.

    Notes
    -----
    Units: printed as the configuration gives them.
    """
    if not isinstance(config, dict):
        raise ParameterError(f"config: expected a dict, got {type(config).__name__}")

    blocks = [("text", INTRO.format(n_seg=len(SEGMENTS), n_dof=N_DOF))]
    costs = _costs_sentence(config)
    if costs:
        blocks.append(("text", costs))
    unique = _uniqueness_sentence(config)
    if unique:
        blocks.append(("text", unique))
    if not config:
        return blocks + [("text", "The configuration is empty: no settings were recorded.")]
    groups: dict[str, list[tuple[str, str]]] = {}
    for key, value in config.items():
        if key != SETTINGS_KEY:
            groups.setdefault(_topic(str(key)), []).extend(flatten({key: value}))
    for title in [*TOPICS, "Other settings"]:
        if title not in groups:
            continue
        blocks.append(("heading", title))
        blocks += [("item", f"{k}: {v}") for k, v in groups[title]]
    return blocks + settings_blocks(config.get(SETTINGS_KEY, {}))


def settings_blocks(settings: dict, /) -> list[tuple[str, str]]:
    """One heading per stage, one item per setting in declaration order: ``section.key = value unit — doc``.

    ``None`` is shown as ``unset``, an empty list as ``none``; a key no settings class declares (a
    manifest of an older version) comes last, with its value alone.
    """
    blocks = []
    for stage, values in settings.items():
        decls = STAGES[stage].declarations() if stage in STAGES else {}
        blocks.append(("heading", f"Settings: {stage}"))
        for key in [k for k in decls if k in values] + [k for k in values if k not in decls]:
            d, value = decls.get(key), values[key]
            value = "unset" if value is None else "none" if value in ((), []) else value
            shown = "; ".join(f"{k} = {v}" for k, v in flatten({d.key if d else key: value}))
            blocks.append(("item", shown + (f" {d.unit}" if d and d.unit else "") + (f" — {d.doc}" if d else "")))
    return blocks
