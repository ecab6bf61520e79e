# Experiment harnesses: layers above the problem modules that run a problem many times (seeds,
# sweeps, presets) and write results; nothing in lib/ or problems/ depends on them.
add_subdirectory(spacecraft)
