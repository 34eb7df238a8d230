"""What the studies write and draw: files written atomically with their provenance
(``storage``), output directories claimed, locked and committed as one unit
(``directories``) and the figures (``plots``)."""
