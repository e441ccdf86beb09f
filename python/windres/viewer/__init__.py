"""The 3D browser viewer of plans and simulator runs (`windres view`, docs/show-tools.md)."""
