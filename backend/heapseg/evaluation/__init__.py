"""Measuring the Look against simulation truth: one Look with its truth, and accuracy over many heaps."""
