"""The API's models, shared by the service, the CLI and the MCP server: the request
(`request`, its zones and parameters), the plan (`plan`) and the errors (`errors`). They
import nothing of the planning core."""
