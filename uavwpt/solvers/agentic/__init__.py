"""Quality mode: the Initializer, Actor, Critic and Reflector loop; its MCP tools; LLM back
ends. Route quality comes from the tools; every proposal is checked by code."""
