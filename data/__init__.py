"""Sample geodata, case-study scenarios and sweep designs installed with oopgis."""
