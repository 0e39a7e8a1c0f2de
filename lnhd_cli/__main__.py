from lnhd_cli.cli import main

main()
