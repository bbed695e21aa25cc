"""Learned symbols: demonstrations, change-point segmentation, clustering, symbol classifiers and planning."""
