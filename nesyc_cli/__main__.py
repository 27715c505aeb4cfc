from nesyc_cli.cli import main

main()
