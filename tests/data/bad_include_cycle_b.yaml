# b includes a, which includes b.
include:
  - bad_include_cycle_a.yaml
