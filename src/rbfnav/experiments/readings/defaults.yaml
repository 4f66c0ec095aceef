# The library's Config defaults, as the reproduction ran before readings existed; with
# `--criterion v1` it makes that reproduction's tables again. Not a reading of the paper.
summary: the library's defaults (the reproduction before readings; not a reading of the paper)
choice: all (today's defaults)
config: {}
