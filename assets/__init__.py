"""Reference data shipped with warpsph (see SOURCES.md); load it with :mod:`warpsph.references`."""
