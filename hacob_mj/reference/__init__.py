"""The authors\x27 data the package ships (authors.npz; scripts/make_reference.py builds it)."""
