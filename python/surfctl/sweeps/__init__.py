"""Sweeps: a scenario's variants, one variant's run, local or Dask engines, the table and its plot, ``surfctl.sweep``."""
