"""Rollover prediction for ro-ro rolltrailers (Huss, KTH 2013), as plain functions.

Pure physics: numpy (scipy for the simulation), SI units inside, degrees at the edges.
"""

__version__ = "0.1.0"
