"""The SLM route planner: a BERT-style encoder with a pointer decoder, trained by RL.

torch is needed by `policy.py`, `train.py` and `export.py` only; `features.py`,
`augment.py`, `instances.py` and `runtime.py` (inference over onnxruntime) are numpy.
"""
