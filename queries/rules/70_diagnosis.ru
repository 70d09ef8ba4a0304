# Failure diagnosis (paper, Section IV: "reasoning about why a grasp failed"). A failed action
# gets the remedies its outcome's kind suggests in the ontology (g:suggests on PositionError,
# GraspError, LiftError); the hybrid policy reads g:remedy to rule grasps out and to prefer others.
# The link is data: edit g:suggests in the ontology (or in Protégé) and this rule follows.
PREFIX g:      <https://w3id.org/afford/grasping#>
PREFIX rdf:    <http://www.w3.org/1999/02/22-rdf-syntax-ns#>
PREFIX afford: <https://w3id.org/afford/graph/>

INSERT { GRAPH afford:next { ?action g:remedy ?remedy } }
WHERE {
  GRAPH afford:delta { ?action g:actionOutcome ?outcome }
  ?outcome rdf:type ?kind .
  ?kind g:suggests ?remedy .
}
