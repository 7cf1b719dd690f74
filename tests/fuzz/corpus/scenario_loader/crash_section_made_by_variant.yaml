variants:
  - {name: v, set: [rates.bogus.deep=1]}
