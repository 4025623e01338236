"""Sorties: fewer airframes than routes, each airframe flying its sorties one
after another with a pack swap between them; the schedule per airframe and the makespan
objective."""

from .sortie_plan import shape_sorties

__all__ = ["shape_sorties"]
