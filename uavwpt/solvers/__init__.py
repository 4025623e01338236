"""The planning core: model, clustering, allocation (P1), routing (P2), evaluation."""
