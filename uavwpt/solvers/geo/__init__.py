"""Geography of a plan: the local metric frame of a WGS84 layout, GeoJSON, MAVLink missions."""
