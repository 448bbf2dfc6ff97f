"""Everything that imports SUMO (libsumo, traci, sumolib) lives in this subpackage."""
