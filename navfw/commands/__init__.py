"""navfw sub-commands, one module each (argparse set-up plus a main)."""
