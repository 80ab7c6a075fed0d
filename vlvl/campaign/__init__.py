"""Monte-Carlo campaigns on Dask (application layer).

``Campaign(model_or_scenario, dispersions, runs=N, seed=S, metrics=..., criteria=...).run()``: one
compiled model sent once to each worker, every run an independent Dask task, each run's sample a
function of (seed, run index) alone; an embedded ``LocalCluster`` by default, ``scheduler=`` for a
real cluster. See docs/campaigns.md.
"""
from .campaign import Campaign, CampaignError, RunSpec, draw_sample, run_one
from .dispersions import (Choice, Const, Correlated, Dispersion, DispersionError, Normal, TruncatedNormal,
                          Uniform, parse)
from .metrics import MetricError, wilson
from .results import CampaignResult

__all__ = ["Campaign", "CampaignError", "CampaignResult", "Choice", "Const", "Correlated", "Dispersion",
           "DispersionError", "MetricError", "Normal", "RunSpec", "TruncatedNormal", "Uniform", "draw_sample",
           "parse", "run_one", "wilson"]
