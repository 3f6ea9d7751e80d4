# Examples are built out of tree against the installed SDK (see examples/README.md); nothing
# here joins the main build.
