scenario: bad_security
include: part_source.yaml
security: [a, b]
