"""hhv's plots: one module per topic, each function a matplotlib Figure from an hhv result file
(HDF5, opened with h5py) in one style (hhvplot.style). Used by tools/report.py (`hhv reproduce`'s
page, figures as inline SVG) and by the tools/plot_*.py command lines (PNG files).
Debian's python3 with python3-matplotlib and python3-h5py (/usr/bin/python3).
"""
