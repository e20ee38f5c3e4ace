scenario: include_cycle
include: [bad_include_cycle_b.yaml]
