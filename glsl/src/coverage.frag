// coverage.frag: the coverage pass's fragment stage, linked with each draw's own vertex stage
// (so positions are those of the colour pass): the draw's object id + 1 into the R32UI target.
#version 140

uniform uint ObjectId;  // object_id + 1; 0 is "no object"

out uvec4 Id;

void main()
{
    Id = uvec4(ObjectId, 0u, 0u, 0u);
}
