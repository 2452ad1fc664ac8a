"""Scenario files: the spec, reading TOML (no C++), overrides, building the C++ objects, set-up checks, loading.

Within the folder the order is one-way: ``spec`` <- ``toml_values`` <- ``read_faults``,
``overrides``, ``read_control_points`` <- ``read_scenario`` (all without C++) <- ``build`` <-
``setup_checks`` <- ``loading``.
"""
