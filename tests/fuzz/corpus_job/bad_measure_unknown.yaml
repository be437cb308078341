measure: [linear, sigmac]
