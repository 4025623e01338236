"""The local metric frame of a WGS84 layout (`frame`): where the planning core works."""
