"""Deviation predictor (paper Sec. VI): a Social LSTM with attention, trained on simulated flights
and fine-tuned on real ones, and (the default for real drones) a downwash response model fitted on
real flights, shipped as TorchScript and torch.export, that predicts how drones deviate from their
intended paths in each other's downwash. docs/predictor.md documents the data format, the models
and the contract.

    from windres.predict import DeviationPredictor
    pred = DeviationPredictor.load_default()
    future = pred.predict(observed, intended)   # numpy (T_obs, n, 3), (T_future, n, 3) -> (T_future, n, 3)

torch is imported only when a model is loaded or trained (pip install 'windres[predict]').
"""

from windres.predict.dataset import DeviationDataset
from windres.predict.predictor import DeviationPredictor

__all__ = ["DeviationDataset", "DeviationPredictor"]
