"""Plots of cosim's outputs, one module per kind, run as `python3 -m cosim_plots.MODULE ARG`.

  run             a `cosim run` time history (FILE.h5, the layout of src/studies/scene_run.hpp)
  timestep_study  `cosim timestep --study table3 --out DIR` (the paper's Fig. 2)
  timing          `cosim timing --out DIR` (Table 5 and sweeps)
  damping_fit     `cosim damping fit --out DIR`

cosim finds this package through $COSIM_PLOTS_PATH, else beside its executable
(build tree: BUILD/share/cosim/python; installed: PREFIX/share/cosim/python), and runs it
with $COSIM_PYTHON, else `python3` on PATH, else /usr/bin/python3 (Debian's, which has
numpy). Exit codes: 0 written; 2 bad usage or data; 3 numpy, h5py or matplotlib missing
(cosim then reports the plots as skipped and tries the next interpreter).
"""
