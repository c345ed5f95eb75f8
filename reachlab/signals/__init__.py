"""Sampled signals: smoothing and differentiation, movement events, movement metrics.

Pure numerical steps on ``(time, ...)`` arrays; nothing here knows about files or the body model.
"""
