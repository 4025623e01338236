openapi: 3.1.0
info:
  title: uavwpt
  description: 'Plans UAV-enabled wireless power transfer and data collection: hover
    points, one route per UAV, charge and collect times.'
  version: 0.1.0
paths:
  /plan:
    post:
      summary: Post Plan
      description: 'Plan a layout. fast: the plan (200); quality: a job (202); auto
        picks.'
      operationId: post_plan_plan_post
      parameters:
      - name: idempotency-key
        in: header
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 200
          - type: 'null'
          title: Idempotency-Key
      requestBody:
        required: true
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/LayoutRequest'
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Plan'
        '202':
          description: quality job queued
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobAccepted'
        '413':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Request Entity Too Large
        '422':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unprocessable Entity
        '503':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Service Unavailable
  /jobs/{job_id}:
    get:
      summary: Get Job
      description: 'A job''s status: queued, running (with progress), succeeded (with
        the plan),

        failed (with the reason) or cancelled.'
      operationId: get_job_jobs__job_id__get
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobView'
        '404':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Not Found
        '503':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Service Unavailable
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
    delete:
      summary: Delete Job
      description: Cancel a queued or running job (a running one is stopped).
      operationId: delete_job_jobs__job_id__delete
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobView'
        '404':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Not Found
        '503':
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Service Unavailable
        '422':
          description: Validation Error
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/HTTPValidationError'
  /healthz:
    get:
      summary: Healthz
      description: The process is up.
      operationId: healthz_healthz_get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                additionalProperties:
                  type: string
                type: object
                title: Response Healthz Healthz Get
  /readyz:
    get:
      summary: Readyz
      description: 'Ready: the model registry loaded and the job queue reachable.'
      operationId: readyz_readyz_get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema: {}
        '503':
          description: Service Unavailable
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Problem'
  /models:
    get:
      summary: Models
      description: 'The model registry: names, versions, default, sizes and measured
        quality.'
      operationId: models_models_get
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ModelsView'
components:
  schemas:
    AllocationOut:
      properties:
        iotd_id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Iotd Id
        hover_point_id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Hover Point Id
        charge_s:
          type: number
          title: Charge S
        collect_s:
          type: number
          title: Collect S
        harvested_j:
          type: number
          title: Harvested J
      type: object
      required:
      - iotd_id
      - hover_point_id
      - charge_s
      - collect_s
      - harvested_j
      title: AllocationOut
    ChannelParams:
      properties:
        bandwidth_hz:
          type: number
          maximum: 10000000000.0
          minimum: 1000.0
          title: Bandwidth Hz
          description: B
          default: 2000000.0
        beta0_db:
          type: number
          maximum: 0.0
          minimum: -100.0
          title: Beta0 Db
          description: gain at 1 m, LoS
          default: -30.0
        noise_dbw:
          type: number
          maximum: 0.0
          minimum: -200.0
          title: Noise Dbw
          description: sigma^2
          default: -110.0
        nlos_attenuation:
          type: number
          maximum: 1.0
          exclusiveMinimum: 0.0
          title: Nlos Attenuation
          description: mu
          default: 0.8
        harvest_efficiency:
          type: number
          maximum: 1.0
          exclusiveMinimum: 0.0
          title: Harvest Efficiency
          description: eta
          default: 0.9
        alpha_los:
          type: number
          maximum: 6.0
          minimum: 1.0
          title: Alpha Los
          default: 2.5
        alpha_nlos:
          type: number
          maximum: 6.0
          minimum: 1.0
          title: Alpha Nlos
          default: 3.5
        b1:
          type: number
          maximum: 100.0
          minimum: -100.0
          title: B1
          default: -0.45
        b2:
          type: number
          maximum: 10.0
          minimum: -10.0
          title: B2
          default: 0.04
        b3:
          type: number
          maximum: 10.0
          minimum: -10.0
          title: B3
          default: -0.63
        b4:
          type: number
          maximum: 10.0
          minimum: -10.0
          title: B4
          default: 1.63
      additionalProperties: false
      type: object
      title: ChannelParams
      description: Radio channel and harvesting; dB figures as in the paper's table.
    EnergyParts:
      properties:
        flight:
          type: number
          title: Flight
        hover:
          type: number
          title: Hover
        transfer:
          type: number
          title: Transfer
        total:
          type: number
          title: Total
      type: object
      required:
      - flight
      - hover
      - transfer
      - total
      title: EnergyParts
    ExplicitHoverPoint:
      properties:
        id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Id
        x:
          type: number
          maximum: 10000000.0
          minimum: -10000000.0
          title: X
        y:
          type: number
          maximum: 10000000.0
          minimum: -10000000.0
          title: Y
        iotd_ids:
          anyOf:
          - items:
              anyOf:
              - type: integer
              - type: string
                maxLength: 200
            type: array
          - type: 'null'
          title: Iotd Ids
      additionalProperties: false
      type: object
      required:
      - id
      - x
      - y
      title: ExplicitHoverPoint
    HTTPValidationError:
      properties:
        detail:
          items:
            $ref: '#/components/schemas/ValidationError'
          type: array
          title: Detail
      type: object
      title: HTTPValidationError
    HoverPointOut:
      properties:
        id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Id
        x:
          type: number
          title: X
        y:
          type: number
          title: Y
        iotd_ids:
          items:
            anyOf:
            - type: integer
            - type: string
              maxLength: 200
          type: array
          title: Iotd Ids
        data_mb:
          type: number
          title: Data Mb
        charge_s:
          type: number
          title: Charge S
          description: 'T^E: the common charging time'
        collect_s:
          type: number
          title: Collect S
          description: 'max T^C_i: the collect phase'
        energy_j:
          type: number
          title: Energy J
          description: e_k = (P^H + P^T) T^E + P^H max T^C
      type: object
      required:
      - id
      - x
      - y
      - iotd_ids
      - data_mb
      - charge_s
      - collect_s
      - energy_j
      title: HoverPointOut
    HoverPointSpec:
      properties:
        count:
          anyOf:
          - type: integer
            maximum: 100000.0
            minimum: 1.0
          - type: 'null'
          title: Count
        points:
          anyOf:
          - items:
              $ref: '#/components/schemas/ExplicitHoverPoint'
            type: array
            minItems: 1
          - type: 'null'
          title: Points
      additionalProperties: false
      type: object
      title: HoverPointSpec
      description: Either a count K for LS-FCM, or explicit points (clustering is
        skipped).
    Iotd:
      properties:
        id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Id
        x:
          type: number
          maximum: 10000000.0
          minimum: -10000000.0
          title: X
        y:
          type: number
          maximum: 10000000.0
          minimum: -10000000.0
          title: Y
        data_mb:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Data Mb
      additionalProperties: false
      type: object
      required:
      - id
      - x
      - y
      - data_mb
      title: Iotd
    JobAccepted:
      properties:
        job_id:
          type: string
          title: Job Id
        status:
          type: string
          title: Status
        mode:
          type: string
          title: Mode
          default: quality
        mode_reason:
          anyOf:
          - type: string
          - type: 'null'
          title: Mode Reason
        location:
          type: string
          title: Location
      type: object
      required:
      - job_id
      - status
      - location
      title: JobAccepted
    JobView:
      properties:
        job_id:
          type: string
          title: Job Id
        status:
          type: string
          enum:
          - queued
          - running
          - succeeded
          - failed
          - cancelled
          title: Status
        mode:
          type: string
          title: Mode
          default: quality
        mode_reason:
          anyOf:
          - type: string
          - type: 'null'
          title: Mode Reason
        created_at:
          anyOf:
          - type: number
          - type: 'null'
          title: Created At
        started_at:
          anyOf:
          - type: number
          - type: 'null'
          title: Started At
        ended_at:
          anyOf:
          - type: number
          - type: 'null'
          title: Ended At
        attempt:
          type: integer
          title: Attempt
          default: 0
        worker:
          anyOf:
          - type: string
          - type: 'null'
          title: Worker
        retried:
          items:
            type: string
          type: array
          title: Retried
          default: []
        progress:
          anyOf:
          - $ref: '#/components/schemas/Progress'
          - type: 'null'
        plan:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Plan
        reason:
          anyOf:
          - type: string
          - type: 'null'
          title: Reason
      type: object
      required:
      - job_id
      - status
      title: JobView
    LayoutRequest:
      properties:
        depot:
          $ref: '#/components/schemas/Point'
          default:
            x: 500.0
            y: 500.0
        iotds:
          items:
            $ref: '#/components/schemas/Iotd'
          type: array
          minItems: 1
          title: Iotds
        hover_points:
          anyOf:
          - $ref: '#/components/schemas/HoverPointSpec'
          - type: 'null'
        uav:
          $ref: '#/components/schemas/UavParams'
          default:
            battery_wh: 28.304999999999996
            storage_mb: 50.0
            speed_mps: 10.0
            altitude_m: 20.0
            flight_power_w: 75.0
            hover_power_w: 50.0
            transmit_power_w: 10.0
        channel:
          $ref: '#/components/schemas/ChannelParams'
          default:
            bandwidth_hz: 2000000.0
            beta0_db: -30.0
            noise_dbw: -110.0
            nlos_attenuation: 0.8
            harvest_efficiency: 0.9
            alpha_los: 2.5
            alpha_nlos: 3.5
            b1: -0.45
            b2: 0.04
            b3: -0.63
            b4: 1.63
        max_uavs:
          anyOf:
          - type: integer
            maximum: 10000.0
            minimum: 1.0
          - type: 'null'
          title: Max Uavs
        mode:
          type: string
          enum:
          - fast
          - quality
          - auto
          title: Mode
          default: auto
        method:
          anyOf:
          - type: string
            enum:
            - heuristic
            - nn2opt
            - slm
            - agentic
          - type: 'null'
          title: Method
        time_limit_s:
          anyOf:
          - type: number
            maximum: 3600.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Time Limit S
        seed:
          type: integer
          maximum: 4294967295.0
          minimum: 0.0
          title: Seed
          default: 0
        agentic_config:
          type: string
          enum:
          - A1
          - A2
          - A3
          - A4
          - A5
          - A6
          title: Agentic Config
          description: quality mode's agent configuration (the paper's A1..A6)
          default: A6
      additionalProperties: false
      type: object
      required:
      - iotds
      title: LayoutRequest
      description: The body of POST /plan and the input of `uavwpt plan`.
    ModelEntry:
      properties:
        name:
          type: string
          title: Name
        version:
          type: string
          title: Version
        default:
          type: boolean
          title: Default
          default: false
        kind:
          type: string
          title: Kind
          default: onnx
        files:
          items:
            type: string
          type: array
          title: Files
        sha256:
          additionalProperties:
            type: string
          type: object
          title: Sha256
        size_bytes:
          anyOf:
          - type: integer
          - type: 'null'
          title: Size Bytes
        signature:
          additionalProperties: true
          type: object
          title: Signature
          default: {}
        model:
          additionalProperties: true
          type: object
          title: Model
          default: {}
        training:
          additionalProperties: true
          type: object
          title: Training
          default: {}
        quality:
          additionalProperties: true
          type: object
          title: Quality
          default: {}
      type: object
      required:
      - name
      - version
      - files
      - sha256
      title: ModelEntry
    ModelsView:
      properties:
        directory:
          type: string
          title: Directory
        models:
          items:
            $ref: '#/components/schemas/ModelEntry'
          type: array
          title: Models
        fast_planner:
          type: string
          title: Fast Planner
      type: object
      required:
      - directory
      - models
      - fast_planner
      title: ModelsView
      description: 'GET /models: the registry and the planner fast mode uses when
        a request names none.'
    Plan:
      properties:
        hover_points:
          items:
            $ref: '#/components/schemas/HoverPointOut'
          type: array
          title: Hover Points
        routes:
          items:
            $ref: '#/components/schemas/RouteOut'
          type: array
          title: Routes
        allocations:
          items:
            $ref: '#/components/schemas/AllocationOut'
          type: array
          title: Allocations
        unassigned:
          items:
            $ref: '#/components/schemas/Unassigned'
          type: array
          title: Unassigned
        summary:
          $ref: '#/components/schemas/Summary'
      type: object
      required:
      - hover_points
      - routes
      - allocations
      - unassigned
      - summary
      title: Plan
    Point:
      properties:
        x:
          type: number
          maximum: 10000000.0
          minimum: -10000000.0
          title: X
        y:
          type: number
          maximum: 10000000.0
          minimum: -10000000.0
          title: Y
      additionalProperties: false
      type: object
      required:
      - x
      - y
      title: Point
    Problem:
      properties:
        type:
          type: string
          title: Type
          default: about:blank
        title:
          type: string
          title: Title
        status:
          type: integer
          title: Status
        code:
          type: string
          title: Code
        detail:
          anyOf:
          - type: string
          - type: 'null'
          title: Detail
        errors:
          items:
            additionalProperties: true
            type: object
          type: array
          title: Errors
          default: []
      type: object
      required:
      - title
      - status
      - code
      title: Problem
    Progress:
      properties:
        stage:
          anyOf:
          - type: string
          - type: 'null'
          title: Stage
        iteration:
          anyOf:
          - type: integer
          - type: 'null'
          title: Iteration
        best_energy_wh:
          anyOf:
          - type: number
          - type: 'null'
          title: Best Energy Wh
        best_length_m:
          anyOf:
          - type: number
          - type: 'null'
          title: Best Length M
        elapsed_s:
          anyOf:
          - type: number
          - type: 'null'
          title: Elapsed S
        hover_points:
          anyOf:
          - type: integer
          - type: 'null'
          title: Hover Points
      type: object
      title: Progress
    RouteOut:
      properties:
        uav:
          type: integer
          title: Uav
        hover_point_ids:
          items:
            anyOf:
            - type: integer
            - type: string
              maxLength: 200
          type: array
          title: Hover Point Ids
          description: visiting order; the depot is implicit at both ends
        length_m:
          type: number
          title: Length M
        flight_s:
          type: number
          title: Flight S
        data_mb:
          type: number
          title: Data Mb
        energy_j:
          $ref: '#/components/schemas/EnergyParts'
        battery_used:
          type: number
          title: Battery Used
          description: total energy / battery, 0..1 when feasible
      type: object
      required:
      - uav
      - hover_point_ids
      - length_m
      - flight_s
      - data_mb
      - energy_j
      - battery_used
      title: RouteOut
    Solver:
      properties:
        method:
          type: string
          title: Method
        version:
          type: string
          title: Version
        model:
          anyOf:
          - type: string
          - type: 'null'
          title: Model
        iterations:
          anyOf:
          - type: integer
          - type: 'null'
          title: Iterations
        stopped_by:
          anyOf:
          - type: string
            enum:
            - converged
            - iterations
            - time_limit
          - type: 'null'
          title: Stopped By
          description: 'why the route search stopped: converged (no better plan in
            the last iterations, counted in work: the same request and seed give the
            same plan), iterations, or time_limit (the cap on the clock: only then
            may two runs differ)'
        start:
          anyOf:
          - type: string
          - type: 'null'
          title: Start
          description: 'the start the returned routes grew from: savings, slm (the
            SLM''s decoded plan), sweep i, ...'
        mode:
          anyOf:
          - type: string
          - type: 'null'
          title: Mode
        mode_reason:
          anyOf:
          - type: string
          - type: 'null'
          title: Mode Reason
        agentic:
          anyOf:
          - additionalProperties: true
            type: object
          - type: 'null'
          title: Agentic
          description: 'quality mode: configuration, back end, degraded, LLM calls
            and tokens, tool calls'
      type: object
      required:
      - method
      - version
      title: Solver
    Summary:
      properties:
        uav_count:
          type: integer
          title: Uav Count
        hover_point_count:
          type: integer
          title: Hover Point Count
        total_length_m:
          type: number
          title: Total Length M
        total_energy_wh:
          type: number
          title: Total Energy Wh
        energy_wh:
          $ref: '#/components/schemas/EnergyParts'
        feasible:
          type: boolean
          title: Feasible
        violations:
          items:
            $ref: '#/components/schemas/Violation'
          type: array
          title: Violations
        solver:
          $ref: '#/components/schemas/Solver'
        timings_ms:
          additionalProperties:
            type: number
          type: object
          title: Timings Ms
        notes:
          items:
            type: string
          type: array
          title: Notes
          default: []
      type: object
      required:
      - uav_count
      - hover_point_count
      - total_length_m
      - total_energy_wh
      - energy_wh
      - feasible
      - violations
      - solver
      - timings_ms
      title: Summary
    UavParams:
      properties:
        battery_wh:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Battery Wh
          description: 'E_max: 2550 mAh at 11.1 V (3S LiPo nominal)'
          default: 28.304999999999996
        storage_mb:
          type: number
          maximum: 1000000000.0
          exclusiveMinimum: 0.0
          title: Storage Mb
          description: C_max
          default: 50.0
        speed_mps:
          type: number
          maximum: 500.0
          minimum: 0.1
          title: Speed Mps
          default: 10.0
        altitude_m:
          type: number
          maximum: 10000.0
          minimum: 1.0
          title: Altitude M
          description: H
          default: 20.0
        flight_power_w:
          type: number
          maximum: 1000000.0
          minimum: 0.001
          title: Flight Power W
          description: P^F
          default: 75.0
        hover_power_w:
          type: number
          maximum: 1000000.0
          minimum: 0.0
          title: Hover Power W
          description: P^H
          default: 50.0
        transmit_power_w:
          type: number
          maximum: 1000000.0
          minimum: 0.001
          title: Transmit Power W
          description: P^T
          default: 10.0
      additionalProperties: false
      type: object
      title: UavParams
      description: 'A UAV as the API names it; energies in Wh, data in MB, SI otherwise.
        The bounds keep

        the arithmetic finite; they are far outside any real UAV.'
    Unassigned:
      properties:
        id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Id
        reason:
          type: string
          title: Reason
      type: object
      required:
      - id
      - reason
      title: Unassigned
    ValidationError:
      properties:
        loc:
          items:
            anyOf:
            - type: string
            - type: integer
          type: array
          title: Location
        msg:
          type: string
          title: Message
        type:
          type: string
          title: Error Type
        input:
          title: Input
        ctx:
          type: object
          title: Context
      type: object
      required:
      - loc
      - msg
      - type
      title: ValidationError
    Violation:
      properties:
        kind:
          type: string
          title: Kind
        subject:
          type: string
          title: Subject
        detail:
          type: string
          title: Detail
      type: object
      required:
      - kind
      - subject
      - detail
      title: Violation
