"""uavwpt: planning for UAV-enabled wireless power transfer and data collection."""

__version__ = "0.1.0"
