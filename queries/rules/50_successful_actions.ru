# Rule 50: actions that lead to success, and actions that fail.
#
# Paper, Section III.A: action ≡ actions ⊓ affords(object) ⊓ leadsTo(Success).
# From A subClassOf Grasp (so Action) and A subClassOf (leadsTo value o) with o a Success, the
# ontology's definition SuccessfulAction ≡ Action and (leadsTo some Success) entails
# A subClassOf SuccessfulAction (OWL 2 RL scm-svf1 with cls-hv, then scm-int); likewise
# FailedAction for the failure outcomes.
PREFIX g:      <https://w3id.org/afford/grasping#>
PREFIX rdf:    <http://www.w3.org/1999/02/22-rdf-syntax-ns#>
PREFIX rdfs:   <http://www.w3.org/2000/01/rdf-schema#>
PREFIX afford: <https://w3id.org/afford/graph/>

INSERT { GRAPH afford:next { ?action rdfs:subClassOf g:SuccessfulAction } }
WHERE {
  GRAPH afford:delta { ?action g:actionOutcome ?outcome }
  ?outcome rdf:type g:Success .
} ;

INSERT { GRAPH afford:next { ?action rdfs:subClassOf g:FailedAction } }
WHERE {
  GRAPH afford:delta { ?action g:actionOutcome ?outcome }
  ?outcome rdf:type ?failure .
  VALUES ?failure { g:PositionError g:GraspError g:LiftError g:SimulationError }
}
