"""reachlab.study.publish: what the study report draws (legends of non-converged strategies)."""
import pandas as pd

import reachlab as rl
from reachlab.study.publish import flagged_styles


def test_figure_legends_mark_non_converged_strategies():
    records = pd.DataFrame({"target": ["high", "low", "low"], "cost": ["power", "power", "com"],
                            "converged": [True, False, True], "error": ["", "", ""]})
    styles = flagged_styles(records)
    assert styles.label("power") == "min Power (not converged: low)"
    assert styles.label("com") == "min COM"
    assert rl.figures.DEFAULT_STYLES.label("power") == "min Power"  # the default registry is untouched
