"""hacob-mj: HACOB (Forestier & Oudeyer, CogSci 2016) reproduced in MuJoCo."""
__version__ = "0.1.0"
