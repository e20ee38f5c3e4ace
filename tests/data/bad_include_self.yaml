scenario: include_self
include: bad_include_self.yaml
