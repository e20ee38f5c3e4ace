scenario: include_missing
include: no_such_file.yaml
components: []
