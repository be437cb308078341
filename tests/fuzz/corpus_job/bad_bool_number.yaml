W: 16
Q: yes
