"""The documented commands on committed results (ctest committed_results_commands)."""
