#!/usr/bin/env python3
"""Write a text (given as an argument) to a file atomically. Usage: write_text.py OUT TEXT"""
import sys

from wfutil import fail, write_text

if __name__ == "__main__":
    if len(sys.argv) != 3:
        fail("write_text", "usage: write_text.py OUT TEXT", 2)
    write_text(sys.argv[1], sys.argv[2])
    print(f"write_text: wrote {sys.argv[1]}")
