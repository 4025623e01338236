"""Re-planning a mission in flight: from the plan being flown and each started route's
state to a plan that changes only what is worth changing (docs/replan.md)."""
