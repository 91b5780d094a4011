"""Finite-element check of the crack model: a cracked pinion sector meshed by gmsh, solved by scikit-fem.

The potential-energy method (`gearlib.physics.mesh_stiffness`, `gearlib.physics.crack`) models a pitch-circle
crack by narrowing the tooth's section between c and g to h_c1 + h_x. This package computes the
same quantity independently, by two-dimensional elasticity:

* Geometry: a sector of the pinion with the cracked tooth in the middle and
  ``teeth_each_side`` healthy teeth on each side, from the tip circle down to the bore radius
  r_int. The tooth form is the one `gearlib.physics.geometry` assumes: the involute flank, and below the
  form circle the trochoidal fillet cut by the rack's tip round of radius
  rho = c m / (1 - sin alpha_0) (the round that sets theta_f), ending on the root circle at
  theta_f. The sector is fixed on the bore arc and on its two radial cuts (they stand for the
  rest of the gear body).
* Crack: the paper's, from point c (loaded flank, pitch circle), straight, at angle alpha to the
  normal of the centreline towards the tip (tip q sin(alpha) closer to the centreline and
  q cos(alpha) higher, as in `gearlib.physics.crack`), depth q. Or the root crack of
  `gearlib.physics.root_crack` (``location="root"``): the same straight line, its mouth on the
  trochoidal fillet at the radius where the potential-energy tooth's flank begins (r_b for the
  pinion), the fillet split there (`crack.crack_line`: one mouth and one direction for both).
  A zero-width slit: the mesh is built with the crack line embedded, then its nodes (all but the
  tip) are duplicated and the elements on one side moved onto the copies.
* Contact of the crack faces: unilateral (the faces may open, never pass through each other),
  with Coulomb friction of coefficient mu (0: frictionless).
  The faces match node for node, so the contact is written at the node pairs of the two faces.
* Elasticity: plane stress with thickness L (the face width), quadratic triangles (P2). Plane
  stress because the potential-energy model it is checked against is a beam of modulus E and
  G = E / (2 (1 + nu)), i.e. plane stress; plane strain (E / (1 - nu^2)) would make every
  compliance about 9 % smaller for steel and so change the healthy comparison, not the ratio
  of cracked to healthy.
* Load: a unit force along the line of action (normal to the involute at the contact point d
  of path position s), spread uniformly over a patch of the flank of the Hertzian contact width
  2 b at the configuration's load (`hertz_half_width_m`). C(s) is the mean displacement of the
  patch along the force per unit force [m/N] (the work-conjugate displacement).

The crack's added compliance dC(s, q) = C(s, q) - C(s, 0) is the quantity to trust: the healthy
C(s, 0) is computed on the same mesh with the two crack faces tied node to node (which is the
uncracked body, to round-off), so the local indentation under the patch cancels.

Solution: K is factorised once per crack depth (scipy's SuperLU). The contact is condensed to
the crack-face node pairs: with B the matrix of the relative normal and tangential displacement
of the pairs, W = B K^-1 B^T and the gap of the open crack g0 = B K^-1 f, the contact forces p
minimise 1/2 p^T W p + g0^T p over p_n >= 0 and |p_t| <= mu p_n (the dual of the Signorini
problem with Tresca friction, solved by bounded least squares; Coulomb friction by a fixed point
on the normal forces; stuck faces by a shrinking set of tangentially tied pairs), and C = f^T K^-1 f + g0^T p. One factorisation serves every load position.

Modules: `settings` (`FEMSettings`, `FEMError`), `mesh` (gmsh meshes with the slit, the sector's
outline and fillet), `solve` (`ElasticBody`, the crack-face contact, compliances, patch loads),
`crack` (the cracked pinion sector, `crack_compliance`, dC from a configuration) and
`comparison` (`pem_fem_comparison`, the PEM against FE), and `tooth_faults` (the chipped tip and the
spall through the width: the faulted sector against the healthy one on one mesh). gmsh and scikit-fem are imported
where they are used, at the first mesh and the first body.
"""
