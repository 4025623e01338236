"""The operator's view: one HTML page that draws a plan (map, timeline, battery, summary).

The service serves it at GET /v1/view with its scripts and styles as files of the package
(`static/`: the page's own and the vendored Leaflet); `uavwpt view` writes the same page as
one self-contained file with the plan inside. This package knows the plan's models and
formats (uavwpt.solvers) and nothing of the service or the CLI.
"""
