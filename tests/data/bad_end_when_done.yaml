# end_when_done names a component that is not in the scenario.
scenario: bad_end
end_when_done: [ticker, tickr]
components:
  - name: ticker
    type: Ticker
    outputs: {out: /examples/ticks}
