# Entailment 10: class membership through subclass chains (OWL 2 RL cax-sco), computed once when
# the ontology is loaded.
#
# x rdf:type C and C rdfs:subClassOf D give x rdf:type D. The conclusions go to the entailed
# graph (afford:entailed), where the per-attempt rules (queries/rules/) look memberships up
# directly, e.g. `?value rdf:type g:GraspRegion` for the value of a recorded grasp, rather than
# walking `rdf:type/rdfs:subClassOf*` through the ontology on every attempt.
#
# Semi-naive, as the rules: GRAPH afford:delta holds what is new this round (first the loaded
# ontology, then the previous round's conclusions); conclusions go to afford:next. Run to a
# fixpoint, the two operations give the whole chain.
PREFIX rdf:    <http://www.w3.org/1999/02/22-rdf-syntax-ns#>
PREFIX rdfs:   <http://www.w3.org/2000/01/rdf-schema#>
PREFIX afford: <https://w3id.org/afford/graph/>

INSERT { GRAPH afford:next { ?x rdf:type ?super } }
WHERE {
  GRAPH afford:delta { ?x rdf:type ?class }
  ?class rdfs:subClassOf ?super .
  FILTER(isIRI(?super))
} ;

INSERT { GRAPH afford:next { ?x rdf:type ?super } }
WHERE {
  GRAPH afford:delta { ?class rdfs:subClassOf ?super }
  ?x rdf:type ?class .
  FILTER(isIRI(?super))
}
