# Rule 40: what each recorded action uses and leads to.
#
# Paper, Section III.A: "newAction uses(graspRegion), newAction uses(graspForce) and newAction
# hasOutcome(outcome)". The writer states A subClassOf (uses value r), (uses value f) and
# (leadsTo value o). The rule indexes them as g:actionRegion, g:actionForce and g:actionOutcome, by
# the class of the value (cax-sco: r is a GraspRegion through its value class, a membership the
# entailed graph holds: queries/entailment/10).
# The writer adds an action's restrictions with the action, so they are matched inside the delta.
PREFIX g:      <https://w3id.org/afford/grasping#>
PREFIX owl:    <http://www.w3.org/2002/07/owl#>
PREFIX rdf:    <http://www.w3.org/1999/02/22-rdf-syntax-ns#>
PREFIX rdfs:   <http://www.w3.org/2000/01/rdf-schema#>
PREFIX afford: <https://w3id.org/afford/graph/>

INSERT { GRAPH afford:next { ?action g:actionRegion ?value } }
WHERE {
  GRAPH afford:delta {
    ?action rdfs:subClassOf ?restriction .
    ?restriction owl:onProperty g:uses ; owl:hasValue ?value .
  }
  ?value rdf:type g:GraspRegion .
} ;

INSERT { GRAPH afford:next { ?action g:actionForce ?value } }
WHERE {
  GRAPH afford:delta {
    ?action rdfs:subClassOf ?restriction .
    ?restriction owl:onProperty g:uses ; owl:hasValue ?value .
  }
  ?value rdf:type g:GraspForce .
} ;

INSERT { GRAPH afford:next { ?action g:actionOutcome ?value } }
WHERE {
  GRAPH afford:delta {
    ?action rdfs:subClassOf ?restriction .
    ?restriction owl:onProperty g:leadsTo ; owl:hasValue ?value .
  }
}
