# Rule 20: class membership of perceived objects.
#
# Paper, Section III.A: object ≡ objectType ⊓ hasShape(shape) ⊓ hasSize(size).
# OWL 2 RL cls-int1 with cls-hv1 and cax-sco: an individual x that is an ObjectType (through any
# chain of subclasses) with x hasShape s and x hasSize z is a member of the learned type T whose
# definition is ObjectType and (hasShape value s) and (hasSize value z).
# Two forms: a new type meets known objects, and a new object meets known types. "An ObjectType
# through any chain of subclasses" is looked up in the entailed graph (queries/entailment/10).
PREFIX g:      <https://w3id.org/afford/grasping#>
PREFIX rdf:    <http://www.w3.org/1999/02/22-rdf-syntax-ns#>
PREFIX afford: <https://w3id.org/afford/graph/>

INSERT { GRAPH afford:next { ?object rdf:type ?type } }
WHERE {
  GRAPH afford:delta { ?type g:typeShape ?shape }
  ?type g:typeSize ?size .
  ?object g:hasShape ?shape ; g:hasSize ?size ; rdf:type g:ObjectType .
} ;

INSERT { GRAPH afford:next { ?object rdf:type ?type } }
WHERE {
  GRAPH afford:delta { ?object g:hasShape ?shape }
  ?object g:hasSize ?size ; rdf:type g:ObjectType .
  ?type g:typeShape ?shape ; g:typeSize ?size .
}
