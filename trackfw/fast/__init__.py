"""The compiled fast path: numba kernels of the standard components' fusion cycle.

A ground-floor package (it imports nothing above ``trackfw.tracks``): the kernels
(:mod:`~trackfw.fast.stages`, :mod:`~trackfw.fast.cycle`, the assignment solver
:mod:`~trackfw.fast.lsap`, the closed-form algebra :mod:`~trackfw.fast.algebra`), the
vocabulary the components use to declare their kernel (:mod:`~trackfw.fast.layout`,
:mod:`~trackfw.fast.spec`), the packed track table (:mod:`~trackfw.fast.table`), the
call of one frame (:mod:`~trackfw.fast.path`) and the reported rows of a drive read in
place (:mod:`~trackfw.fast.report`). numba is optional at run time
(:func:`trackfw.fast.jit.available`); the numpy path is the reference the kernels are
tested against. Importing this package does not import numba: the components import
:mod:`~trackfw.fast.spec` to declare their kernels, and numba is loaded on the first
compiled frame.
"""
