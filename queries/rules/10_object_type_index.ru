# Rule 10: index each learned object type by the shape and size in its definition.
#
# Paper, Section III.A: a new object type is "a new sub-class to objectType and the object properties
# newSubClass hasSize(size) and newSubClass hasShape(shape)". The writer states it as
#   T owl:equivalentClass (ObjectType and (hasShape value s) and (hasSize value z)).
# OWL 2 RL cls-int2 and cls-hv2 read on that axiom give T subClassOf (hasShape value s); the rule
# records it as the annotation T g:typeShape s (and g:typeSize z), which the policies query.
#
# Semi-naive: GRAPH afford:delta holds what is new this round; conclusions go to afford:next, and
# the engine keeps only those not yet known (so no rule needs a NOT EXISTS of its own).
PREFIX g:      <https://w3id.org/afford/grasping#>
PREFIX owl:    <http://www.w3.org/2002/07/owl#>
PREFIX rdf:    <http://www.w3.org/1999/02/22-rdf-syntax-ns#>
PREFIX afford: <https://w3id.org/afford/graph/>

INSERT { GRAPH afford:next { ?type g:typeShape ?shape } }
WHERE {
  GRAPH afford:delta {
    ?type owl:equivalentClass ?definition .
    ?definition owl:intersectionOf ?members .
    ?members rdf:rest*/rdf:first ?restriction .
    ?restriction owl:onProperty g:hasShape ; owl:hasValue ?shape .
  }
} ;

INSERT { GRAPH afford:next { ?type g:typeSize ?size } }
WHERE {
  GRAPH afford:delta {
    ?type owl:equivalentClass ?definition .
    ?definition owl:intersectionOf ?members .
    ?members rdf:rest*/rdf:first ?restriction .
    ?restriction owl:onProperty g:hasSize ; owl:hasValue ?size .
  }
}
