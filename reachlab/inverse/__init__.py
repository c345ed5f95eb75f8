"""Inverse optimal control: which weighted mix of cost terms explains a subject's reach.

``reference`` (a subject's mean trial at one target), ``discrepancy`` (simulation vs reference,
with its gradient in the controller parameters), ``implicit`` (the inner constrained problem,
its KKT polish and the hypergradient by implicit differentiation), ``weight_fit`` (the outer search
over the weight simplex) and ``validate`` (cross-validation, comparators, bootstrap).
"""
