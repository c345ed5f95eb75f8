from reachlab.cli.main import main

main()
