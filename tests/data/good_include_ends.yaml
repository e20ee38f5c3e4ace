# Includes a scenario that ends by itself; this one does not (its own file has no end_when_done).
scenario: include_ends
include: good_end_when_done.yaml
components: []
