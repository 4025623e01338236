"""A plan's outputs, above the plan: GeoJSON (cut at the antimeridian), MAVLink missions
(QGC WPL 110, QGroundControl `.plan`), fences, the plan's map and its schedule chart. They
read the plan and the local frame, nothing else of the planning core."""
