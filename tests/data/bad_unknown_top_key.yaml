scenario: unknown_top_key
domian: 3
components: []
