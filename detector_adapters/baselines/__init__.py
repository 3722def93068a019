"""Practitioner baselines in Python on OpenCV: background subtraction and dense flow, with periodicity."""
