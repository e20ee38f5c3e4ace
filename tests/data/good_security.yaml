scenario: secured
include: part_source.yaml
security: ../security_dir
