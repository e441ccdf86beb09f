"""Show tools: the Skybrush compiled show (.skyc) and Crazyswarm2 exports, and the .skyc import
(docs/show-tools.md)."""
