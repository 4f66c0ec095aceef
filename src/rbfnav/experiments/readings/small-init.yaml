# Initial V at 1e-5 of the obstacle-free world's values, not 1e-3: the paper gives no scale, and
# at 1e-3 V in front of paper-fig3's block (5e-4 to 1.2e-3) is moved by the 1e-4 penalty by about
# a tenth, less than the gamma of the reflex's own backup; at 1e-5 the penalty exceeds V there,
# so that "the value function in their neighbourhood will be smaller" (section 4.1) can happen.
# Argued in docs/algorithm.md and committed before any run of the claims on it.
summary: initial V at scale 1e-5, where the 1e-4 penalty exceeds V near obstacles
choice: initial V
extends: paper
config:
  init_scale: 1.0e-5
