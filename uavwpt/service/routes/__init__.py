"""The API's routes, one router per concern: plan, jobs, ops."""
