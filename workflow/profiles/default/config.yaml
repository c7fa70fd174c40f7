# Local run on this machine: two cores, one cell per core.
cores: 2
keep-going: false
printshellcmds: false
rerun-incomplete: true
