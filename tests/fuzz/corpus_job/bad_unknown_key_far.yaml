W: 16
temperature: 300
