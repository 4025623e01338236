"""The FastAPI service: POST /plan, jobs, models, health and metrics."""
