openapi: 3.1.0
info:
  title: uavwpt
  description: 'Plans UAV-enabled wireless power transfer and data collection: hover
    points, one route per UAV, charge and collect times.'
  version: 0.1.0
paths:
  /v1/plan:
    post:
      tags:
      - plans
      summary: Post Plan
      description: 'Plan a layout. fast: the plan (200); quality: a job (202); auto
        picks.'
      operationId: createPlan
      security:
      - HTTPBearer: []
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
            examples:
              six_sensors:
                summary: six sensors, three hover points, a fast plan
                value:
                  depot:
                    x: 500.0
                    y: 500.0
                  iotds:
                  - id: s0
                    x: 420.0
                    y: 610.0
                    data_mb: 0.4
                  - id: s1
                    x: 445.0
                    y: 640.0
                    data_mb: 0.3
                  - id: s2
                    x: 700.0
                    y: 520.0
                    data_mb: 0.5
                  - id: s3
                    x: 720.0
                    y: 480.0
                    data_mb: 0.2
                  - id: s4
                    x: 560.0
                    y: 300.0
                    data_mb: 0.4
                  - id: s5
                    x: 530.0
                    y: 280.0
                    data_mb: 0.3
                  hover_points:
                    count: 3
                  mode: fast
                  time_limit_s: 1.0
                  start_time: '2026-12-14T08:00:00Z'
              quality_job:
                summary: the same as a quality job (202, then GET the job)
                value:
                  depot:
                    x: 500.0
                    y: 500.0
                  iotds:
                  - id: s0
                    x: 420.0
                    y: 610.0
                    data_mb: 0.4
                  - id: s1
                    x: 445.0
                    y: 640.0
                    data_mb: 0.3
                  - id: s2
                    x: 700.0
                    y: 520.0
                    data_mb: 0.5
                  - id: s3
                    x: 720.0
                    y: 480.0
                    data_mb: 0.2
                  - id: s4
                    x: 560.0
                    y: 300.0
                    data_mb: 0.4
                  - id: s5
                    x: 530.0
                    y: 280.0
                    data_mb: 0.3
                  hover_points:
                    count: 3
                  mode: quality
                  time_limit_s: 5.0
                  start_time: '2026-12-14T08:00:00Z'
              fleet_latlon:
                summary: 'a fleet in lat/lon: two depots, two UAV types (each route
                  says its uav_type and depot; send Accept: application/geo+json for
                  GeoJSON)'
                value:
                  depots:
                  - id: north
                    lat: 48.1409
                    lon: 11.575
                  - id: south
                    lat: 48.133
                    lon: 11.571
                  fleet:
                  - id: quad
                    depot: north
                    count: 2
                    uav: {}
                  - id: wing
                    depot: south
                    count: 1
                    uav:
                      battery_wh: 50.0
                      storage_mb: 60.0
                      speed_mps: 16.0
                      altitude_m: 30.0
                      flight_power_w: 60.0
                      hover_power_w: 120.0
                      transmit_power_w: 10.0
                  iotds:
                  - id: s0
                    lat: 48.138
                    lon: 11.5741
                    data_mb: 0.4
                  - id: s1
                    lat: 48.1383
                    lon: 11.5745
                    data_mb: 0.3
                  - id: s2
                    lat: 48.136
                    lon: 11.579
                    data_mb: 0.5
                  - id: s3
                    lat: 48.1352
                    lon: 11.5793
                    data_mb: 0.2
                  - id: s4
                    lat: 48.1345
                    lon: 11.5722
                    data_mb: 0.4
                  - id: s5
                    lat: 48.1342
                    lon: 11.5718
                    data_mb: 0.3
                  hover_points:
                    count: 3
                  mode: fast
                  time_limit_s: 1.0
      responses:
        '200':
          description: 'a fast plan; with `Accept: application/geo+json` as GeoJSON
            (a 422 not_geographic for a plan without lat/lon)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Plan'
              example:
                schema_version: '1.5'
                depots:
                - id: depot
                  x: 500.0
                  y: 500.0
                hover_points:
                - id: 0
                  x: 545.0000582763267
                  y: 290.0000388508845
                  uav_type: default
                  iotd_ids:
                  - s4
                  - s5
                  data_mb: 0.7
                  charge_s: 39.21929047037763
                  collect_s: 5.198516195701565
                  energy_j: 2613.0832380077363
                  served_before: false
                - id: 1
                  x: 432.49995634215855
                  y: 624.9999476105903
                  uav_type: default
                  iotd_ids:
                  - s0
                  - s1
                  data_mb: 0.7
                  charge_s: 49.89464997296867
                  collect_s: 5.852261412224294
                  energy_j: 3286.2920689893353
                  served_before: false
                - id: 2
                  x: 709.9963042948262
                  y: 500.00739141034757
                  uav_type: default
                  iotd_ids:
                  - s2
                  - s3
                  data_mb: 0.7
                  charge_s: 98.80035850394535
                  collect_s: 9.178654784374785
                  energy_j: 6386.954249455461
                  served_before: false
                routes:
                - uav: 0
                  uav_type: default
                  depot: depot
                  hover_point_ids:
                  - 1
                  - 2
                  - 0
                  length_m: 928.2462974685343
                  flight_s: 92.82462974685343
                  duration_s: 300.96836108644567
                  data_mb: 2.0999999999999996
                  energy_j:
                    flight: 6961.847231014007
                    hover: 10407.186566979615
                    transfer: 1879.1429894729165
                    total: 19248.17678746654
                  battery_used: 0.18889651207547292
                  reserve_j: 0.0
                  steps:
                  - type: start
                    x: 500.0
                    y: 500.0
                    altitude_m: 0.0
                    arrival_s: 0.0
                    departure_s: 0.0
                    distance_m: 0.0
                    energy_used_j: 0.0
                    battery_left_j: 101897.99999999999
                    data_mb: 0.0
                    arrival_time: '2026-12-14T08:00:00Z'
                    departure_time: '2026-12-14T08:00:00Z'
                  - type: hover
                    hover_point_id: 1
                    x: 432.49995634215855
                    y: 624.9999476105903
                    altitude_m: 20.0
                    arrival_s: 14.206070109801946
                    departure_s: 69.95298149499492
                    distance_m: 142.06070109801945
                    energy_used_j: 4351.7473272244815
                    battery_left_j: 97546.2526727755
                    data_mb: 0.7
                    arrival_time: '2026-12-14T08:00:14.206070Z'
                    departure_time: '2026-12-14T08:01:09.952981Z'
                  - type: hover
                    hover_point_id: 2
                    x: 709.9963042948262
                    y: 500.00739141034757
                    altitude_m: 20.0
                    arrival_s: 100.38772516609208
                    departure_s: 208.3667384544122
                    distance_m: 446.408137808991
                    energy_used_j: 13021.307352012229
                    battery_left_j: 88876.69264798776
                    data_mb: 1.4
                    arrival_time: '2026-12-14T08:01:40.387725Z'
                    departure_time: '2026-12-14T08:03:28.366738Z'
                  - type: hover
                    hover_point_id: 0
                    x: 545.0000582763267
                    y: 290.0000388508845
                    altitude_m: 20.0
                    arrival_s: 235.0738254032413
                    departure_s: 279.4916320693205
                    distance_m: 713.4790072972821
                    energy_used_j: 17637.42211118215
                    battery_left_j: 84260.57788881783
                    data_mb: 2.0999999999999996
                    arrival_time: '2026-12-14T08:03:55.073825Z'
                    departure_time: '2026-12-14T08:04:39.491632Z'
                  - type: end
                    x: 500.0
                    y: 500.0
                    altitude_m: 0.0
                    arrival_s: 300.96836108644567
                    departure_s: 300.96836108644567
                    distance_m: 928.2462974685343
                    energy_used_j: 19248.176787466542
                    battery_left_j: 82649.82321253345
                    data_mb: 2.0999999999999996
                    arrival_time: '2026-12-14T08:05:00.968361Z'
                    departure_time: '2026-12-14T08:05:00.968361Z'
                  status: planned
                  served_hover_point_ids: []
                  airframe: default-1
                  sortie: 1
                allocations:
                - iotd_id: s0
                  hover_point_id: 1
                  x: 420.0
                  y: 610.0
                  charge_s: 49.89464997296867
                  collect_s: 5.852261412224294
                  harvested_j: 7.404932276061637e-05
                - iotd_id: s1
                  hover_point_id: 1
                  x: 445.0
                  y: 640.0
                  charge_s: 49.89464997296867
                  collect_s: 1.148405056691832
                  harvested_j: 7.404846666850582e-05
                - iotd_id: s2
                  hover_point_id: 2
                  x: 700.0
                  y: 520.0
                  charge_s: 98.80035850394535
                  collect_s: 9.178654784374785
                  harvested_j: 0.00011535408263758462
                - iotd_id: s3
                  hover_point_id: 2
                  x: 720.0
                  y: 480.0
                  charge_s: 98.80035850394535
                  collect_s: 0.31959641664686117
                  harvested_j: 0.0001151926746954431
                - iotd_id: s4
                  hover_point_id: 0
                  x: 560.0
                  y: 300.0
                  charge_s: 39.21929047037763
                  collect_s: 5.198516195701565
                  harvested_j: 6.605690765488919e-05
                - iotd_id: s5
                  hover_point_id: 0
                  x: 530.0
                  y: 280.0
                  charge_s: 39.21929047037763
                  collect_s: 1.1146068012192523
                  harvested_j: 6.605612957093603e-05
                unassigned: []
                summary:
                  uav_count: 1
                  hover_point_count: 3
                  total_length_m: 928.2462974685343
                  total_energy_wh: 5.3467157742962605
                  energy_wh:
                    flight: 1.9338464530594464
                    hover: 2.8908851574943375
                    transfer: 0.5219841637424768
                    total: 5.3467157742962605
                  feasible: true
                  violations: []
                  solver:
                    method: heuristic
                    version: 0.1.0
                    stopped_by: converged
                    start: savings
                    mode: fast
                    mode_reason: requested
                  timings_ms:
                    cluster: 544.767
                    allocate: 0.084
                    route: 111.194
                    evaluate: 0.515
                    total: 657.361
                  notes:
                  - LS-FCM with K=3
                  frame:
                    kind: local
                  makespan_s: 300.96836108644567
                  makespan_bound_s: 300.96836108644567
                  packs_used: 1
                schedule:
                - airframe: default-1
                  uav_type: default
                  depot: depot
                  sorties:
                  - sortie: 1
                    uav: 0
                    pack: 1
                    start_s: 0.0
                    end_s: 300.96836108644567
                    start_time: '2026-12-14T08:00:00Z'
                    end_time: '2026-12-14T08:05:00.968361Z'
                  end_s: 300.96836108644567
            application/geo+json:
              schema:
                type: object
                title: PlanFeatureCollection
                description: 'RFC 7946, WGS84 positions [lon, lat]: depots, hover
                  points and IoTDs as Points, each route a LineString from its depot
                  back to it (a MultiLineString when cut at the antimeridian), each
                  no-fly zone a Polygon or MultiPolygon; properties.kind says which'
                required:
                - type
                - features
                properties:
                  type:
                    const: FeatureCollection
                  bbox:
                    type: array
                    items:
                      type: number
                    minItems: 4
                    maxItems: 4
                    description: '[west, south, east, north]; west > east across the
                      antimeridian'
                  features:
                    type: array
                    items:
                      type: object
                      required:
                      - type
                      - geometry
                      - properties
                      properties:
                        type:
                          const: Feature
                        id:
                          type: string
                          description: kind/id, e.g. hover_point/3
                        geometry:
                          anyOf:
                          - type: object
                            required:
                            - type
                            - coordinates
                            properties:
                              type:
                                enum:
                                - Point
                                - LineString
                                - MultiLineString
                                - Polygon
                                - MultiPolygon
                              coordinates:
                                type: array
                          - type: 'null'
                        properties:
                          anyOf:
                          - properties:
                              kind:
                                const: depot
                                default: depot
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Id
                            required:
                            - id
                            title: DepotProperties
                            type: object
                          - properties:
                              kind:
                                const: hover_point
                                default: hover_point
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Id
                              uav_type:
                                anyOf:
                                - type: string
                                - type: 'null'
                                title: Uav Type
                              iotd_ids:
                                items:
                                  anyOf:
                                  - type: integer
                                  - maxLength: 200
                                    type: string
                                title: Iotd Ids
                                type: array
                              data_mb:
                                title: Data Mb
                                type: number
                              charge_s:
                                title: Charge S
                                type: number
                              collect_s:
                                title: Collect S
                                type: number
                              energy_j:
                                title: Energy J
                                type: number
                            required:
                            - id
                            - uav_type
                            - iotd_ids
                            - data_mb
                            - charge_s
                            - collect_s
                            - energy_j
                            title: HoverPointProperties
                            type: object
                          - properties:
                              kind:
                                const: iotd
                                default: iotd
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Id
                              hover_point_id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                - type: 'null'
                                description: the hover point serving it; for an unassigned
                                  IoTD, the one left out with it
                                title: Hover Point Id
                              charge_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Charge S
                              collect_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Collect S
                              harvested_j:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Harvested J
                              code:
                                anyOf:
                                - enum:
                                  - storage_exceeded_alone
                                  - battery_exceeded_alone
                                  - unreachable
                                  - uav_limit
                                  - in_no_fly_zone
                                  - data_lost
                                  - makespan_limit
                                  - wind_limit
                                  type: string
                                - type: 'null'
                                description: 'unassigned: why, as a stable code'
                                title: Code
                              reason:
                                anyOf:
                                - type: string
                                - type: 'null'
                                title: Reason
                            required:
                            - id
                            - hover_point_id
                            title: IotdProperties
                            type: object
                          - properties:
                              kind:
                                const: route
                                default: route
                                title: Kind
                                type: string
                              uav:
                                title: Uav
                                type: integer
                              uav_type:
                                title: Uav Type
                                type: string
                              depot:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Depot
                              hover_point_ids:
                                items:
                                  anyOf:
                                  - type: integer
                                  - maxLength: 200
                                    type: string
                                title: Hover Point Ids
                                type: array
                              length_m:
                                title: Length M
                                type: number
                              duration_s:
                                title: Duration S
                                type: number
                              energy_j:
                                $ref: '#/components/schemas/EnergyParts'
                                description: flight, hover, transfer and total, J
                              battery_used:
                                title: Battery Used
                                type: number
                              data_mb:
                                title: Data Mb
                                type: number
                              airframe:
                                anyOf:
                                - type: string
                                - type: 'null'
                                description: the drone flying it
                                title: Airframe
                              sortie:
                                anyOf:
                                - type: integer
                                - type: 'null'
                                description: its place among the airframe's sorties
                                title: Sortie
                              start_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                description: take-off, s from the mission's start
                                title: Start S
                              airspeeds_mps:
                                anyOf:
                                - items:
                                    anyOf:
                                    - type: number
                                    - type: 'null'
                                  type: array
                                - type: 'null'
                                description: each leg's airspeed, m/s, in the order
                                  of the line's steps (the leg that leaves each step;
                                  null where unknown); only when the plan's steps
                                  carry airspeeds
                                title: Airspeeds Mps
                            required:
                            - uav
                            - uav_type
                            - depot
                            - hover_point_ids
                            - length_m
                            - duration_s
                            - energy_j
                            - battery_used
                            - data_mb
                            title: RouteProperties
                            type: object
                          - properties:
                              kind:
                                const: no_fly_zone
                                default: no_fly_zone
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - type: string
                                title: Id
                              floor_m:
                                title: Floor M
                                type: number
                              ceiling_m:
                                anyOf:
                                - type: number
                                - type: 'null'
                                description: 'none: unlimited'
                                title: Ceiling M
                              applies:
                                description: whether the routes avoid it (it applies
                                  to a UAV type of the fleet)
                                title: Applies
                                type: boolean
                            required:
                            - id
                            - floor_m
                            - ceiling_m
                            - applies
                            title: ZoneProperties
                            type: object
          headers:
            Vary:
              description: 'Accept: the answer depends on it (JSON or GeoJSON)'
              schema:
                type: string
        '202':
          description: quality job queued
          headers:
            Location:
              description: 'the job: GET for status and plan, DELETE to cancel'
              schema:
                type: string
            Retry-After:
              description: seconds to wait before the first poll
              schema:
                type: integer
          links:
            getJob:
              operationId: getJob
              parameters:
                job_id: $response.body#/job_id
              description: the job's status, progress and plan
            cancelJob:
              operationId: cancelJob
              parameters:
                job_id: $response.body#/job_id
              description: cancel the job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobAccepted'
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unauthorized
        '413':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Request Entity Too Large
        '422':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unprocessable Entity
        '429':
          headers:
            Retry-After:
              description: seconds to wait before the first poll
              schema:
                type: integer
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Too Many Requests
        '503':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Service Unavailable
  /v1/jobs:
    get:
      tags:
      - jobs
      summary: List Jobs
      description: 'The jobs, newest first, a page at a time (plans left out: GET
        the job for it).'
      operationId: listJobs
      security:
      - HTTPBearer: []
      parameters:
      - name: status
        in: query
        required: false
        schema:
          anyOf:
          - enum:
            - queued
            - running
            - succeeded
            - failed
            - cancelled
            type: string
          - type: 'null'
          description: only these
          title: Status
        description: only these
      - name: limit
        in: query
        required: false
        schema:
          type: integer
          maximum: 200
          minimum: 1
          default: 50
          title: Limit
      - name: cursor
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 200
          - type: 'null'
          title: Cursor
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobList'
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unauthorized
        '422':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unprocessable Entity
        '503':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Service Unavailable
  /v1/jobs/{job_id}:
    get:
      tags:
      - jobs
      summary: Get Job
      description: 'A job''s status: queued, running (with progress), succeeded (with
        the plan),

        failed (with the reason) or cancelled. GeoJSON asked for: the plan as GeoJSON
        once

        the job has succeeded, the job view until then.'
      operationId: getJob
      security:
      - HTTPBearer: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: 'the job; once succeeded, with `Accept: application/geo+json`
            its plan as GeoJSON (a 422 not_geographic for a plan without lat/lon)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobView'
            application/geo+json:
              schema:
                type: object
                title: PlanFeatureCollection
                description: 'RFC 7946, WGS84 positions [lon, lat]: depots, hover
                  points and IoTDs as Points, each route a LineString from its depot
                  back to it (a MultiLineString when cut at the antimeridian), each
                  no-fly zone a Polygon or MultiPolygon; properties.kind says which'
                required:
                - type
                - features
                properties:
                  type:
                    const: FeatureCollection
                  bbox:
                    type: array
                    items:
                      type: number
                    minItems: 4
                    maxItems: 4
                    description: '[west, south, east, north]; west > east across the
                      antimeridian'
                  features:
                    type: array
                    items:
                      type: object
                      required:
                      - type
                      - geometry
                      - properties
                      properties:
                        type:
                          const: Feature
                        id:
                          type: string
                          description: kind/id, e.g. hover_point/3
                        geometry:
                          anyOf:
                          - type: object
                            required:
                            - type
                            - coordinates
                            properties:
                              type:
                                enum:
                                - Point
                                - LineString
                                - MultiLineString
                                - Polygon
                                - MultiPolygon
                              coordinates:
                                type: array
                          - type: 'null'
                        properties:
                          anyOf:
                          - properties:
                              kind:
                                const: depot
                                default: depot
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Id
                            required:
                            - id
                            title: DepotProperties
                            type: object
                          - properties:
                              kind:
                                const: hover_point
                                default: hover_point
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Id
                              uav_type:
                                anyOf:
                                - type: string
                                - type: 'null'
                                title: Uav Type
                              iotd_ids:
                                items:
                                  anyOf:
                                  - type: integer
                                  - maxLength: 200
                                    type: string
                                title: Iotd Ids
                                type: array
                              data_mb:
                                title: Data Mb
                                type: number
                              charge_s:
                                title: Charge S
                                type: number
                              collect_s:
                                title: Collect S
                                type: number
                              energy_j:
                                title: Energy J
                                type: number
                            required:
                            - id
                            - uav_type
                            - iotd_ids
                            - data_mb
                            - charge_s
                            - collect_s
                            - energy_j
                            title: HoverPointProperties
                            type: object
                          - properties:
                              kind:
                                const: iotd
                                default: iotd
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Id
                              hover_point_id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                - type: 'null'
                                description: the hover point serving it; for an unassigned
                                  IoTD, the one left out with it
                                title: Hover Point Id
                              charge_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Charge S
                              collect_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Collect S
                              harvested_j:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Harvested J
                              code:
                                anyOf:
                                - enum:
                                  - storage_exceeded_alone
                                  - battery_exceeded_alone
                                  - unreachable
                                  - uav_limit
                                  - in_no_fly_zone
                                  - data_lost
                                  - makespan_limit
                                  - wind_limit
                                  type: string
                                - type: 'null'
                                description: 'unassigned: why, as a stable code'
                                title: Code
                              reason:
                                anyOf:
                                - type: string
                                - type: 'null'
                                title: Reason
                            required:
                            - id
                            - hover_point_id
                            title: IotdProperties
                            type: object
                          - properties:
                              kind:
                                const: route
                                default: route
                                title: Kind
                                type: string
                              uav:
                                title: Uav
                                type: integer
                              uav_type:
                                title: Uav Type
                                type: string
                              depot:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Depot
                              hover_point_ids:
                                items:
                                  anyOf:
                                  - type: integer
                                  - maxLength: 200
                                    type: string
                                title: Hover Point Ids
                                type: array
                              length_m:
                                title: Length M
                                type: number
                              duration_s:
                                title: Duration S
                                type: number
                              energy_j:
                                $ref: '#/components/schemas/EnergyParts'
                                description: flight, hover, transfer and total, J
                              battery_used:
                                title: Battery Used
                                type: number
                              data_mb:
                                title: Data Mb
                                type: number
                              airframe:
                                anyOf:
                                - type: string
                                - type: 'null'
                                description: the drone flying it
                                title: Airframe
                              sortie:
                                anyOf:
                                - type: integer
                                - type: 'null'
                                description: its place among the airframe's sorties
                                title: Sortie
                              start_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                description: take-off, s from the mission's start
                                title: Start S
                              airspeeds_mps:
                                anyOf:
                                - items:
                                    anyOf:
                                    - type: number
                                    - type: 'null'
                                  type: array
                                - type: 'null'
                                description: each leg's airspeed, m/s, in the order
                                  of the line's steps (the leg that leaves each step;
                                  null where unknown); only when the plan's steps
                                  carry airspeeds
                                title: Airspeeds Mps
                            required:
                            - uav
                            - uav_type
                            - depot
                            - hover_point_ids
                            - length_m
                            - duration_s
                            - energy_j
                            - battery_used
                            - data_mb
                            title: RouteProperties
                            type: object
                          - properties:
                              kind:
                                const: no_fly_zone
                                default: no_fly_zone
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - type: string
                                title: Id
                              floor_m:
                                title: Floor M
                                type: number
                              ceiling_m:
                                anyOf:
                                - type: number
                                - type: 'null'
                                description: 'none: unlimited'
                                title: Ceiling M
                              applies:
                                description: whether the routes avoid it (it applies
                                  to a UAV type of the fleet)
                                title: Applies
                                type: boolean
                            required:
                            - id
                            - floor_m
                            - ceiling_m
                            - applies
                            title: ZoneProperties
                            type: object
          headers:
            Retry-After:
              description: 'while queued or running: seconds until the next poll'
              schema:
                type: integer
            Vary:
              description: 'Accept: the answer depends on it (JSON or GeoJSON)'
              schema:
                type: string
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unauthorized
        '404':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Not Found
        '422':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unprocessable Entity
        '503':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Service Unavailable
    delete:
      tags:
      - jobs
      summary: Cancel Job
      description: Cancel a queued or running job (a running one is stopped); 409
        if it has ended.
      operationId: cancelJob
      security:
      - HTTPBearer: []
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
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unauthorized
        '404':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Not Found
        '409':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Conflict
        '422':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unprocessable Entity
        '503':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Service Unavailable
  /v1/missions:
    post:
      tags:
      - missions
      summary: Post Mission
      description: 'A route of a plan as a mission: home at its depot, take-off to
        the hover altitude,

        a waypoint per hover point holding for its charge and collect time (and one
        at each

        bend round a no-fly zone), return to launch; or, format fence, the zones that
        apply

        as a geofence. The plan must have lat/lon (a layout in lat/lon, or with `origin`).'
      operationId: createMission
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/MissionRequest'
        required: true
      responses:
        '200':
          description: 'the mission file: format wpl (and fence) as text/plain, qgc
            as application/json'
          headers:
            Content-Disposition:
              description: attachment; filename=uav<N>.waypoints, uav<N>.plan or uav<N>.fence.waypoints
              schema:
                type: string
          content:
            text/plain:
              schema:
                type: string
              example: "QGC WPL 110\n0\t1\t0\t16\t0.000000\t0\t0\t0\t48.10000000\t\
                11.50000000\t0.000\t1\n1\t0\t3\t22\t0.000000\t0\t0\t0\t48.10000000\t\
                11.50000000\t20.000\t1\n2\t0\t3\t16\t7.172115\t0\t0\t0\t48.10003590\t\
                11.50406144\t20.000\t1\n3\t0\t2\t20\t0.000000\t0\t0\t0\t0.00000000\t\
                0.00000000\t0.000\t1\n"
            application/json:
              schema:
                $ref: '#/components/schemas/QgcPlan'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: Request Entity Too Large
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: the body is not valid (invalid_layout), the plan has no lat/lon
            (not_geographic), or no route is flown by `uav` or is that sortie of `airframe`
            (unknown_route)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '503':
          description: Service Unavailable
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - HTTPBearer: []
  /v1/models:
    get:
      tags:
      - models
      summary: Models
      description: 'The model registry: names, versions, default, sizes and measured
        quality.'
      operationId: getModels
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ModelsView'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '503':
          description: Service Unavailable
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - HTTPBearer: []
  /plan:
    post:
      tags:
      - plans
      summary: Post Plan
      description: 'Plan a layout. fast: the plan (200); quality: a job (202); auto
        picks.'
      operationId: createPlanLegacy
      deprecated: true
      security:
      - HTTPBearer: []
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
            examples:
              six_sensors:
                summary: six sensors, three hover points, a fast plan
                value:
                  depot:
                    x: 500.0
                    y: 500.0
                  iotds:
                  - id: s0
                    x: 420.0
                    y: 610.0
                    data_mb: 0.4
                  - id: s1
                    x: 445.0
                    y: 640.0
                    data_mb: 0.3
                  - id: s2
                    x: 700.0
                    y: 520.0
                    data_mb: 0.5
                  - id: s3
                    x: 720.0
                    y: 480.0
                    data_mb: 0.2
                  - id: s4
                    x: 560.0
                    y: 300.0
                    data_mb: 0.4
                  - id: s5
                    x: 530.0
                    y: 280.0
                    data_mb: 0.3
                  hover_points:
                    count: 3
                  mode: fast
                  time_limit_s: 1.0
                  start_time: '2026-12-14T08:00:00Z'
              quality_job:
                summary: the same as a quality job (202, then GET the job)
                value:
                  depot:
                    x: 500.0
                    y: 500.0
                  iotds:
                  - id: s0
                    x: 420.0
                    y: 610.0
                    data_mb: 0.4
                  - id: s1
                    x: 445.0
                    y: 640.0
                    data_mb: 0.3
                  - id: s2
                    x: 700.0
                    y: 520.0
                    data_mb: 0.5
                  - id: s3
                    x: 720.0
                    y: 480.0
                    data_mb: 0.2
                  - id: s4
                    x: 560.0
                    y: 300.0
                    data_mb: 0.4
                  - id: s5
                    x: 530.0
                    y: 280.0
                    data_mb: 0.3
                  hover_points:
                    count: 3
                  mode: quality
                  time_limit_s: 5.0
                  start_time: '2026-12-14T08:00:00Z'
              fleet_latlon:
                summary: 'a fleet in lat/lon: two depots, two UAV types (each route
                  says its uav_type and depot; send Accept: application/geo+json for
                  GeoJSON)'
                value:
                  depots:
                  - id: north
                    lat: 48.1409
                    lon: 11.575
                  - id: south
                    lat: 48.133
                    lon: 11.571
                  fleet:
                  - id: quad
                    depot: north
                    count: 2
                    uav: {}
                  - id: wing
                    depot: south
                    count: 1
                    uav:
                      battery_wh: 50.0
                      storage_mb: 60.0
                      speed_mps: 16.0
                      altitude_m: 30.0
                      flight_power_w: 60.0
                      hover_power_w: 120.0
                      transmit_power_w: 10.0
                  iotds:
                  - id: s0
                    lat: 48.138
                    lon: 11.5741
                    data_mb: 0.4
                  - id: s1
                    lat: 48.1383
                    lon: 11.5745
                    data_mb: 0.3
                  - id: s2
                    lat: 48.136
                    lon: 11.579
                    data_mb: 0.5
                  - id: s3
                    lat: 48.1352
                    lon: 11.5793
                    data_mb: 0.2
                  - id: s4
                    lat: 48.1345
                    lon: 11.5722
                    data_mb: 0.4
                  - id: s5
                    lat: 48.1342
                    lon: 11.5718
                    data_mb: 0.3
                  hover_points:
                    count: 3
                  mode: fast
                  time_limit_s: 1.0
      responses:
        '200':
          description: 'a fast plan; with `Accept: application/geo+json` as GeoJSON
            (a 422 not_geographic for a plan without lat/lon)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Plan'
              example:
                schema_version: '1.5'
                depots:
                - id: depot
                  x: 500.0
                  y: 500.0
                hover_points:
                - id: 0
                  x: 545.0000582763267
                  y: 290.0000388508845
                  uav_type: default
                  iotd_ids:
                  - s4
                  - s5
                  data_mb: 0.7
                  charge_s: 39.21929047037763
                  collect_s: 5.198516195701565
                  energy_j: 2613.0832380077363
                  served_before: false
                - id: 1
                  x: 432.49995634215855
                  y: 624.9999476105903
                  uav_type: default
                  iotd_ids:
                  - s0
                  - s1
                  data_mb: 0.7
                  charge_s: 49.89464997296867
                  collect_s: 5.852261412224294
                  energy_j: 3286.2920689893353
                  served_before: false
                - id: 2
                  x: 709.9963042948262
                  y: 500.00739141034757
                  uav_type: default
                  iotd_ids:
                  - s2
                  - s3
                  data_mb: 0.7
                  charge_s: 98.80035850394535
                  collect_s: 9.178654784374785
                  energy_j: 6386.954249455461
                  served_before: false
                routes:
                - uav: 0
                  uav_type: default
                  depot: depot
                  hover_point_ids:
                  - 1
                  - 2
                  - 0
                  length_m: 928.2462974685343
                  flight_s: 92.82462974685343
                  duration_s: 300.96836108644567
                  data_mb: 2.0999999999999996
                  energy_j:
                    flight: 6961.847231014007
                    hover: 10407.186566979615
                    transfer: 1879.1429894729165
                    total: 19248.17678746654
                  battery_used: 0.18889651207547292
                  reserve_j: 0.0
                  steps:
                  - type: start
                    x: 500.0
                    y: 500.0
                    altitude_m: 0.0
                    arrival_s: 0.0
                    departure_s: 0.0
                    distance_m: 0.0
                    energy_used_j: 0.0
                    battery_left_j: 101897.99999999999
                    data_mb: 0.0
                    arrival_time: '2026-12-14T08:00:00Z'
                    departure_time: '2026-12-14T08:00:00Z'
                  - type: hover
                    hover_point_id: 1
                    x: 432.49995634215855
                    y: 624.9999476105903
                    altitude_m: 20.0
                    arrival_s: 14.206070109801946
                    departure_s: 69.95298149499492
                    distance_m: 142.06070109801945
                    energy_used_j: 4351.7473272244815
                    battery_left_j: 97546.2526727755
                    data_mb: 0.7
                    arrival_time: '2026-12-14T08:00:14.206070Z'
                    departure_time: '2026-12-14T08:01:09.952981Z'
                  - type: hover
                    hover_point_id: 2
                    x: 709.9963042948262
                    y: 500.00739141034757
                    altitude_m: 20.0
                    arrival_s: 100.38772516609208
                    departure_s: 208.3667384544122
                    distance_m: 446.408137808991
                    energy_used_j: 13021.307352012229
                    battery_left_j: 88876.69264798776
                    data_mb: 1.4
                    arrival_time: '2026-12-14T08:01:40.387725Z'
                    departure_time: '2026-12-14T08:03:28.366738Z'
                  - type: hover
                    hover_point_id: 0
                    x: 545.0000582763267
                    y: 290.0000388508845
                    altitude_m: 20.0
                    arrival_s: 235.0738254032413
                    departure_s: 279.4916320693205
                    distance_m: 713.4790072972821
                    energy_used_j: 17637.42211118215
                    battery_left_j: 84260.57788881783
                    data_mb: 2.0999999999999996
                    arrival_time: '2026-12-14T08:03:55.073825Z'
                    departure_time: '2026-12-14T08:04:39.491632Z'
                  - type: end
                    x: 500.0
                    y: 500.0
                    altitude_m: 0.0
                    arrival_s: 300.96836108644567
                    departure_s: 300.96836108644567
                    distance_m: 928.2462974685343
                    energy_used_j: 19248.176787466542
                    battery_left_j: 82649.82321253345
                    data_mb: 2.0999999999999996
                    arrival_time: '2026-12-14T08:05:00.968361Z'
                    departure_time: '2026-12-14T08:05:00.968361Z'
                  status: planned
                  served_hover_point_ids: []
                  airframe: default-1
                  sortie: 1
                allocations:
                - iotd_id: s0
                  hover_point_id: 1
                  x: 420.0
                  y: 610.0
                  charge_s: 49.89464997296867
                  collect_s: 5.852261412224294
                  harvested_j: 7.404932276061637e-05
                - iotd_id: s1
                  hover_point_id: 1
                  x: 445.0
                  y: 640.0
                  charge_s: 49.89464997296867
                  collect_s: 1.148405056691832
                  harvested_j: 7.404846666850582e-05
                - iotd_id: s2
                  hover_point_id: 2
                  x: 700.0
                  y: 520.0
                  charge_s: 98.80035850394535
                  collect_s: 9.178654784374785
                  harvested_j: 0.00011535408263758462
                - iotd_id: s3
                  hover_point_id: 2
                  x: 720.0
                  y: 480.0
                  charge_s: 98.80035850394535
                  collect_s: 0.31959641664686117
                  harvested_j: 0.0001151926746954431
                - iotd_id: s4
                  hover_point_id: 0
                  x: 560.0
                  y: 300.0
                  charge_s: 39.21929047037763
                  collect_s: 5.198516195701565
                  harvested_j: 6.605690765488919e-05
                - iotd_id: s5
                  hover_point_id: 0
                  x: 530.0
                  y: 280.0
                  charge_s: 39.21929047037763
                  collect_s: 1.1146068012192523
                  harvested_j: 6.605612957093603e-05
                unassigned: []
                summary:
                  uav_count: 1
                  hover_point_count: 3
                  total_length_m: 928.2462974685343
                  total_energy_wh: 5.3467157742962605
                  energy_wh:
                    flight: 1.9338464530594464
                    hover: 2.8908851574943375
                    transfer: 0.5219841637424768
                    total: 5.3467157742962605
                  feasible: true
                  violations: []
                  solver:
                    method: heuristic
                    version: 0.1.0
                    stopped_by: converged
                    start: savings
                    mode: fast
                    mode_reason: requested
                  timings_ms:
                    cluster: 544.767
                    allocate: 0.084
                    route: 111.194
                    evaluate: 0.515
                    total: 657.361
                  notes:
                  - LS-FCM with K=3
                  frame:
                    kind: local
                  makespan_s: 300.96836108644567
                  makespan_bound_s: 300.96836108644567
                  packs_used: 1
                schedule:
                - airframe: default-1
                  uav_type: default
                  depot: depot
                  sorties:
                  - sortie: 1
                    uav: 0
                    pack: 1
                    start_s: 0.0
                    end_s: 300.96836108644567
                    start_time: '2026-12-14T08:00:00Z'
                    end_time: '2026-12-14T08:05:00.968361Z'
                  end_s: 300.96836108644567
            application/geo+json:
              schema:
                type: object
                title: PlanFeatureCollection
                description: 'RFC 7946, WGS84 positions [lon, lat]: depots, hover
                  points and IoTDs as Points, each route a LineString from its depot
                  back to it (a MultiLineString when cut at the antimeridian), each
                  no-fly zone a Polygon or MultiPolygon; properties.kind says which'
                required:
                - type
                - features
                properties:
                  type:
                    const: FeatureCollection
                  bbox:
                    type: array
                    items:
                      type: number
                    minItems: 4
                    maxItems: 4
                    description: '[west, south, east, north]; west > east across the
                      antimeridian'
                  features:
                    type: array
                    items:
                      type: object
                      required:
                      - type
                      - geometry
                      - properties
                      properties:
                        type:
                          const: Feature
                        id:
                          type: string
                          description: kind/id, e.g. hover_point/3
                        geometry:
                          anyOf:
                          - type: object
                            required:
                            - type
                            - coordinates
                            properties:
                              type:
                                enum:
                                - Point
                                - LineString
                                - MultiLineString
                                - Polygon
                                - MultiPolygon
                              coordinates:
                                type: array
                          - type: 'null'
                        properties:
                          anyOf:
                          - properties:
                              kind:
                                const: depot
                                default: depot
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Id
                            required:
                            - id
                            title: DepotProperties
                            type: object
                          - properties:
                              kind:
                                const: hover_point
                                default: hover_point
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Id
                              uav_type:
                                anyOf:
                                - type: string
                                - type: 'null'
                                title: Uav Type
                              iotd_ids:
                                items:
                                  anyOf:
                                  - type: integer
                                  - maxLength: 200
                                    type: string
                                title: Iotd Ids
                                type: array
                              data_mb:
                                title: Data Mb
                                type: number
                              charge_s:
                                title: Charge S
                                type: number
                              collect_s:
                                title: Collect S
                                type: number
                              energy_j:
                                title: Energy J
                                type: number
                            required:
                            - id
                            - uav_type
                            - iotd_ids
                            - data_mb
                            - charge_s
                            - collect_s
                            - energy_j
                            title: HoverPointProperties
                            type: object
                          - properties:
                              kind:
                                const: iotd
                                default: iotd
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Id
                              hover_point_id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                - type: 'null'
                                description: the hover point serving it; for an unassigned
                                  IoTD, the one left out with it
                                title: Hover Point Id
                              charge_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Charge S
                              collect_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Collect S
                              harvested_j:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Harvested J
                              code:
                                anyOf:
                                - enum:
                                  - storage_exceeded_alone
                                  - battery_exceeded_alone
                                  - unreachable
                                  - uav_limit
                                  - in_no_fly_zone
                                  - data_lost
                                  - makespan_limit
                                  - wind_limit
                                  type: string
                                - type: 'null'
                                description: 'unassigned: why, as a stable code'
                                title: Code
                              reason:
                                anyOf:
                                - type: string
                                - type: 'null'
                                title: Reason
                            required:
                            - id
                            - hover_point_id
                            title: IotdProperties
                            type: object
                          - properties:
                              kind:
                                const: route
                                default: route
                                title: Kind
                                type: string
                              uav:
                                title: Uav
                                type: integer
                              uav_type:
                                title: Uav Type
                                type: string
                              depot:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Depot
                              hover_point_ids:
                                items:
                                  anyOf:
                                  - type: integer
                                  - maxLength: 200
                                    type: string
                                title: Hover Point Ids
                                type: array
                              length_m:
                                title: Length M
                                type: number
                              duration_s:
                                title: Duration S
                                type: number
                              energy_j:
                                $ref: '#/components/schemas/EnergyParts'
                                description: flight, hover, transfer and total, J
                              battery_used:
                                title: Battery Used
                                type: number
                              data_mb:
                                title: Data Mb
                                type: number
                              airframe:
                                anyOf:
                                - type: string
                                - type: 'null'
                                description: the drone flying it
                                title: Airframe
                              sortie:
                                anyOf:
                                - type: integer
                                - type: 'null'
                                description: its place among the airframe's sorties
                                title: Sortie
                              start_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                description: take-off, s from the mission's start
                                title: Start S
                              airspeeds_mps:
                                anyOf:
                                - items:
                                    anyOf:
                                    - type: number
                                    - type: 'null'
                                  type: array
                                - type: 'null'
                                description: each leg's airspeed, m/s, in the order
                                  of the line's steps (the leg that leaves each step;
                                  null where unknown); only when the plan's steps
                                  carry airspeeds
                                title: Airspeeds Mps
                            required:
                            - uav
                            - uav_type
                            - depot
                            - hover_point_ids
                            - length_m
                            - duration_s
                            - energy_j
                            - battery_used
                            - data_mb
                            title: RouteProperties
                            type: object
                          - properties:
                              kind:
                                const: no_fly_zone
                                default: no_fly_zone
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - type: string
                                title: Id
                              floor_m:
                                title: Floor M
                                type: number
                              ceiling_m:
                                anyOf:
                                - type: number
                                - type: 'null'
                                description: 'none: unlimited'
                                title: Ceiling M
                              applies:
                                description: whether the routes avoid it (it applies
                                  to a UAV type of the fleet)
                                title: Applies
                                type: boolean
                            required:
                            - id
                            - floor_m
                            - ceiling_m
                            - applies
                            title: ZoneProperties
                            type: object
          headers:
            Vary:
              description: 'Accept: the answer depends on it (JSON or GeoJSON)'
              schema:
                type: string
        '202':
          description: quality job queued
          headers:
            Location:
              description: 'the job: GET for status and plan, DELETE to cancel'
              schema:
                type: string
            Retry-After:
              description: seconds to wait before the first poll
              schema:
                type: integer
          links:
            getJob:
              operationId: getJob
              parameters:
                job_id: $response.body#/job_id
              description: the job's status, progress and plan
            cancelJob:
              operationId: cancelJob
              parameters:
                job_id: $response.body#/job_id
              description: cancel the job
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobAccepted'
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unauthorized
        '413':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Request Entity Too Large
        '422':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unprocessable Entity
        '429':
          headers:
            Retry-After:
              description: seconds to wait before the first poll
              schema:
                type: integer
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Too Many Requests
        '503':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Service Unavailable
  /jobs:
    get:
      tags:
      - jobs
      summary: List Jobs
      description: 'The jobs, newest first, a page at a time (plans left out: GET
        the job for it).'
      operationId: listJobsLegacy
      deprecated: true
      security:
      - HTTPBearer: []
      parameters:
      - name: status
        in: query
        required: false
        schema:
          anyOf:
          - enum:
            - queued
            - running
            - succeeded
            - failed
            - cancelled
            type: string
          - type: 'null'
          description: only these
          title: Status
        description: only these
      - name: limit
        in: query
        required: false
        schema:
          type: integer
          maximum: 200
          minimum: 1
          default: 50
          title: Limit
      - name: cursor
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 200
          - type: 'null'
          title: Cursor
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobList'
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unauthorized
        '422':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unprocessable Entity
        '503':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Service Unavailable
  /jobs/{job_id}:
    get:
      tags:
      - jobs
      summary: Get Job
      description: 'A job''s status: queued, running (with progress), succeeded (with
        the plan),

        failed (with the reason) or cancelled. GeoJSON asked for: the plan as GeoJSON
        once

        the job has succeeded, the job view until then.'
      operationId: getJobLegacy
      deprecated: true
      security:
      - HTTPBearer: []
      parameters:
      - name: job_id
        in: path
        required: true
        schema:
          type: string
          title: Job Id
      responses:
        '200':
          description: 'the job; once succeeded, with `Accept: application/geo+json`
            its plan as GeoJSON (a 422 not_geographic for a plan without lat/lon)'
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/JobView'
            application/geo+json:
              schema:
                type: object
                title: PlanFeatureCollection
                description: 'RFC 7946, WGS84 positions [lon, lat]: depots, hover
                  points and IoTDs as Points, each route a LineString from its depot
                  back to it (a MultiLineString when cut at the antimeridian), each
                  no-fly zone a Polygon or MultiPolygon; properties.kind says which'
                required:
                - type
                - features
                properties:
                  type:
                    const: FeatureCollection
                  bbox:
                    type: array
                    items:
                      type: number
                    minItems: 4
                    maxItems: 4
                    description: '[west, south, east, north]; west > east across the
                      antimeridian'
                  features:
                    type: array
                    items:
                      type: object
                      required:
                      - type
                      - geometry
                      - properties
                      properties:
                        type:
                          const: Feature
                        id:
                          type: string
                          description: kind/id, e.g. hover_point/3
                        geometry:
                          anyOf:
                          - type: object
                            required:
                            - type
                            - coordinates
                            properties:
                              type:
                                enum:
                                - Point
                                - LineString
                                - MultiLineString
                                - Polygon
                                - MultiPolygon
                              coordinates:
                                type: array
                          - type: 'null'
                        properties:
                          anyOf:
                          - properties:
                              kind:
                                const: depot
                                default: depot
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Id
                            required:
                            - id
                            title: DepotProperties
                            type: object
                          - properties:
                              kind:
                                const: hover_point
                                default: hover_point
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Id
                              uav_type:
                                anyOf:
                                - type: string
                                - type: 'null'
                                title: Uav Type
                              iotd_ids:
                                items:
                                  anyOf:
                                  - type: integer
                                  - maxLength: 200
                                    type: string
                                title: Iotd Ids
                                type: array
                              data_mb:
                                title: Data Mb
                                type: number
                              charge_s:
                                title: Charge S
                                type: number
                              collect_s:
                                title: Collect S
                                type: number
                              energy_j:
                                title: Energy J
                                type: number
                            required:
                            - id
                            - uav_type
                            - iotd_ids
                            - data_mb
                            - charge_s
                            - collect_s
                            - energy_j
                            title: HoverPointProperties
                            type: object
                          - properties:
                              kind:
                                const: iotd
                                default: iotd
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Id
                              hover_point_id:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                - type: 'null'
                                description: the hover point serving it; for an unassigned
                                  IoTD, the one left out with it
                                title: Hover Point Id
                              charge_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Charge S
                              collect_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Collect S
                              harvested_j:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Harvested J
                              code:
                                anyOf:
                                - enum:
                                  - storage_exceeded_alone
                                  - battery_exceeded_alone
                                  - unreachable
                                  - uav_limit
                                  - in_no_fly_zone
                                  - data_lost
                                  - makespan_limit
                                  - wind_limit
                                  type: string
                                - type: 'null'
                                description: 'unassigned: why, as a stable code'
                                title: Code
                              reason:
                                anyOf:
                                - type: string
                                - type: 'null'
                                title: Reason
                            required:
                            - id
                            - hover_point_id
                            title: IotdProperties
                            type: object
                          - properties:
                              kind:
                                const: route
                                default: route
                                title: Kind
                                type: string
                              uav:
                                title: Uav
                                type: integer
                              uav_type:
                                title: Uav Type
                                type: string
                              depot:
                                anyOf:
                                - type: integer
                                - maxLength: 200
                                  type: string
                                title: Depot
                              hover_point_ids:
                                items:
                                  anyOf:
                                  - type: integer
                                  - maxLength: 200
                                    type: string
                                title: Hover Point Ids
                                type: array
                              length_m:
                                title: Length M
                                type: number
                              duration_s:
                                title: Duration S
                                type: number
                              energy_j:
                                $ref: '#/components/schemas/EnergyParts'
                                description: flight, hover, transfer and total, J
                              battery_used:
                                title: Battery Used
                                type: number
                              data_mb:
                                title: Data Mb
                                type: number
                              airframe:
                                anyOf:
                                - type: string
                                - type: 'null'
                                description: the drone flying it
                                title: Airframe
                              sortie:
                                anyOf:
                                - type: integer
                                - type: 'null'
                                description: its place among the airframe's sorties
                                title: Sortie
                              start_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                description: take-off, s from the mission's start
                                title: Start S
                              airspeeds_mps:
                                anyOf:
                                - items:
                                    anyOf:
                                    - type: number
                                    - type: 'null'
                                  type: array
                                - type: 'null'
                                description: each leg's airspeed, m/s, in the order
                                  of the line's steps (the leg that leaves each step;
                                  null where unknown); only when the plan's steps
                                  carry airspeeds
                                title: Airspeeds Mps
                            required:
                            - uav
                            - uav_type
                            - depot
                            - hover_point_ids
                            - length_m
                            - duration_s
                            - energy_j
                            - battery_used
                            - data_mb
                            title: RouteProperties
                            type: object
                          - properties:
                              kind:
                                const: no_fly_zone
                                default: no_fly_zone
                                title: Kind
                                type: string
                              id:
                                anyOf:
                                - type: integer
                                - type: string
                                title: Id
                              floor_m:
                                title: Floor M
                                type: number
                              ceiling_m:
                                anyOf:
                                - type: number
                                - type: 'null'
                                description: 'none: unlimited'
                                title: Ceiling M
                              applies:
                                description: whether the routes avoid it (it applies
                                  to a UAV type of the fleet)
                                title: Applies
                                type: boolean
                            required:
                            - id
                            - floor_m
                            - ceiling_m
                            - applies
                            title: ZoneProperties
                            type: object
          headers:
            Retry-After:
              description: 'while queued or running: seconds until the next poll'
              schema:
                type: integer
            Vary:
              description: 'Accept: the answer depends on it (JSON or GeoJSON)'
              schema:
                type: string
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unauthorized
        '404':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Not Found
        '422':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unprocessable Entity
        '503':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Service Unavailable
    delete:
      tags:
      - jobs
      summary: Cancel Job
      description: Cancel a queued or running job (a running one is stopped); 409
        if it has ended.
      operationId: cancelJobLegacy
      deprecated: true
      security:
      - HTTPBearer: []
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
        '401':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unauthorized
        '404':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Not Found
        '409':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Conflict
        '422':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Unprocessable Entity
        '503':
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
          description: Service Unavailable
  /missions:
    post:
      tags:
      - missions
      summary: Post Mission
      description: 'A route of a plan as a mission: home at its depot, take-off to
        the hover altitude,

        a waypoint per hover point holding for its charge and collect time (and one
        at each

        bend round a no-fly zone), return to launch; or, format fence, the zones that
        apply

        as a geofence. The plan must have lat/lon (a layout in lat/lon, or with `origin`).'
      operationId: createMissionLegacy
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/MissionRequest'
        required: true
      responses:
        '200':
          description: 'the mission file: format wpl (and fence) as text/plain, qgc
            as application/json'
          headers:
            Content-Disposition:
              description: attachment; filename=uav<N>.waypoints, uav<N>.plan or uav<N>.fence.waypoints
              schema:
                type: string
          content:
            text/plain:
              schema:
                type: string
              example: "QGC WPL 110\n0\t1\t0\t16\t0.000000\t0\t0\t0\t48.10000000\t\
                11.50000000\t0.000\t1\n1\t0\t3\t22\t0.000000\t0\t0\t0\t48.10000000\t\
                11.50000000\t20.000\t1\n2\t0\t3\t16\t7.172115\t0\t0\t0\t48.10003590\t\
                11.50406144\t20.000\t1\n3\t0\t2\t20\t0.000000\t0\t0\t0\t0.00000000\t\
                0.00000000\t0.000\t1\n"
            application/json:
              schema:
                $ref: '#/components/schemas/QgcPlan'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: Request Entity Too Large
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: the body is not valid (invalid_layout), the plan has no lat/lon
            (not_geographic), or no route is flown by `uav` or is that sortie of `airframe`
            (unknown_route)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '503':
          description: Service Unavailable
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      deprecated: true
      security:
      - HTTPBearer: []
  /models:
    get:
      tags:
      - models
      summary: Models
      description: 'The model registry: names, versions, default, sizes and measured
        quality.'
      operationId: getModelsLegacy
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/ModelsView'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '503':
          description: Service Unavailable
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      deprecated: true
      security:
      - HTTPBearer: []
  /v1/geojson:
    post:
      tags:
      - missions
      summary: Post Geojson
      description: 'A plan''s depots, hover points, IoTDs, routes and no-fly zones
        as GeoJSON, the same

        FeatureCollection `Accept: application/geo+json` gives on POST /v1/plan and
        jobs. The

        plan must have lat/lon (a layout in lat/lon, or with `origin`).'
      operationId: createGeojson
      requestBody:
        content:
          application/json:
            schema:
              $ref: '#/components/schemas/GeojsonRequest'
        required: true
      responses:
        '200':
          description: the plan as a FeatureCollection (RFC 7946), as a fast plan
            or a job gives it
          content:
            application/geo+json:
              schema:
                properties:
                  type:
                    const: FeatureCollection
                  bbox:
                    items:
                      type: number
                    type: array
                    maxItems: 4
                    minItems: 4
                    description: '[west, south, east, north]; west > east across the
                      antimeridian'
                  features:
                    items:
                      properties:
                        type:
                          const: Feature
                        id:
                          type: string
                          description: kind/id, e.g. hover_point/3
                        geometry:
                          anyOf:
                          - properties:
                              type:
                                enum:
                                - Point
                                - LineString
                                - MultiLineString
                                - Polygon
                                - MultiPolygon
                              coordinates:
                                type: array
                            type: object
                            required:
                            - type
                            - coordinates
                          - type: 'null'
                        properties:
                          anyOf:
                          - properties:
                              kind:
                                type: string
                                const: depot
                                title: Kind
                                default: depot
                              id:
                                anyOf:
                                - type: integer
                                - type: string
                                  maxLength: 200
                                title: Id
                            type: object
                            required:
                            - id
                            title: DepotProperties
                          - properties:
                              kind:
                                type: string
                                const: hover_point
                                title: Kind
                                default: hover_point
                              id:
                                anyOf:
                                - type: integer
                                - type: string
                                  maxLength: 200
                                title: Id
                              uav_type:
                                anyOf:
                                - type: string
                                - type: 'null'
                                title: Uav Type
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
                              collect_s:
                                type: number
                                title: Collect S
                              energy_j:
                                type: number
                                title: Energy J
                            type: object
                            required:
                            - id
                            - uav_type
                            - iotd_ids
                            - data_mb
                            - charge_s
                            - collect_s
                            - energy_j
                            title: HoverPointProperties
                          - properties:
                              kind:
                                type: string
                                const: iotd
                                title: Kind
                                default: iotd
                              id:
                                anyOf:
                                - type: integer
                                - type: string
                                  maxLength: 200
                                title: Id
                              hover_point_id:
                                anyOf:
                                - type: integer
                                - type: string
                                  maxLength: 200
                                - type: 'null'
                                title: Hover Point Id
                                description: the hover point serving it; for an unassigned
                                  IoTD, the one left out with it
                              charge_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Charge S
                              collect_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Collect S
                              harvested_j:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Harvested J
                              code:
                                anyOf:
                                - type: string
                                  enum:
                                  - storage_exceeded_alone
                                  - battery_exceeded_alone
                                  - unreachable
                                  - uav_limit
                                  - in_no_fly_zone
                                  - data_lost
                                  - makespan_limit
                                  - wind_limit
                                - type: 'null'
                                title: Code
                                description: 'unassigned: why, as a stable code'
                              reason:
                                anyOf:
                                - type: string
                                - type: 'null'
                                title: Reason
                            type: object
                            required:
                            - id
                            - hover_point_id
                            title: IotdProperties
                          - properties:
                              kind:
                                type: string
                                const: route
                                title: Kind
                                default: route
                              uav:
                                type: integer
                                title: Uav
                              uav_type:
                                type: string
                                title: Uav Type
                              depot:
                                anyOf:
                                - type: integer
                                - type: string
                                  maxLength: 200
                                title: Depot
                              hover_point_ids:
                                items:
                                  anyOf:
                                  - type: integer
                                  - type: string
                                    maxLength: 200
                                type: array
                                title: Hover Point Ids
                              length_m:
                                type: number
                                title: Length M
                              duration_s:
                                type: number
                                title: Duration S
                              energy_j:
                                $ref: '#/components/schemas/EnergyParts'
                                description: flight, hover, transfer and total, J
                              battery_used:
                                type: number
                                title: Battery Used
                              data_mb:
                                type: number
                                title: Data Mb
                              airframe:
                                anyOf:
                                - type: string
                                - type: 'null'
                                title: Airframe
                                description: the drone flying it
                              sortie:
                                anyOf:
                                - type: integer
                                - type: 'null'
                                title: Sortie
                                description: its place among the airframe's sorties
                              start_s:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Start S
                                description: take-off, s from the mission's start
                              airspeeds_mps:
                                anyOf:
                                - items:
                                    anyOf:
                                    - type: number
                                    - type: 'null'
                                  type: array
                                - type: 'null'
                                title: Airspeeds Mps
                                description: each leg's airspeed, m/s, in the order
                                  of the line's steps (the leg that leaves each step;
                                  null where unknown); only when the plan's steps
                                  carry airspeeds
                            type: object
                            required:
                            - uav
                            - uav_type
                            - depot
                            - hover_point_ids
                            - length_m
                            - duration_s
                            - energy_j
                            - battery_used
                            - data_mb
                            title: RouteProperties
                          - properties:
                              kind:
                                type: string
                                const: no_fly_zone
                                title: Kind
                                default: no_fly_zone
                              id:
                                anyOf:
                                - type: integer
                                - type: string
                                title: Id
                              floor_m:
                                type: number
                                title: Floor M
                              ceiling_m:
                                anyOf:
                                - type: number
                                - type: 'null'
                                title: Ceiling M
                                description: 'none: unlimited'
                              applies:
                                type: boolean
                                title: Applies
                                description: whether the routes avoid it (it applies
                                  to a UAV type of the fleet)
                            type: object
                            required:
                            - id
                            - floor_m
                            - ceiling_m
                            - applies
                            title: ZoneProperties
                      type: object
                      required:
                      - type
                      - geometry
                      - properties
                    type: array
                type: object
                required:
                - type
                - features
                title: PlanFeatureCollection
                description: 'RFC 7946, WGS84 positions [lon, lat]: depots, hover
                  points and IoTDs as Points, each route a LineString from its depot
                  back to it (a MultiLineString when cut at the antimeridian), each
                  no-fly zone a Polygon or MultiPolygon; properties.kind says which'
        '401':
          description: Unauthorized
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '413':
          description: Request Entity Too Large
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '422':
          description: the body is not valid (invalid_layout) or the plan has no lat/lon
            (not_geographic)
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '429':
          description: Too Many Requests
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
        '503':
          description: Service Unavailable
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
      security:
      - HTTPBearer: []
  /v1/view:
    get:
      tags:
      - view
      summary: View
      description: 'The operator''s view: a map of the plan (depots, hover points
        in route order, routes

        per UAV, IoTDs, unassigned IoTDs with their code, no-fly zones), a timeline
        and battery

        curve per route, and the summary. The plan comes from a job (`?job=`), a plan
        or

        GeoJSON file dropped or pasted, or a layout planned from the page as a fast
        plan.'
      operationId: getView
      parameters:
      - name: job
        in: query
        required: false
        schema:
          anyOf:
          - type: string
            maxLength: 200
          - type: 'null'
          description: 'a job id: the page shows its plan (asking for the API key
            once, kept in the tab''s session storage)'
          title: Job
        description: 'a job id: the page shows its plan (asking for the API key once,
          kept in the tab''s session storage)'
      responses:
        '200':
          description: the page (text/html) with its Content-Security-Policy
          content:
            text/html:
              schema:
                type: string
        '422':
          description: a query parameter it does not take, or a job id over 200 characters
          content:
            application/problem+json:
              schema:
                $ref: '#/components/schemas/Problem'
  /healthz:
    get:
      tags:
      - operations
      summary: Healthz
      description: The process is up.
      operationId: getHealth
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                additionalProperties:
                  type: string
                type: object
                title: Response Gethealth
  /readyz:
    get:
      tags:
      - operations
      summary: Readyz
      description: 'Ready: the model registry loaded and the job queue reachable.'
      operationId: getReadiness
      responses:
        '200':
          description: Successful Response
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'
        '503':
          description: not ready, and why
          content:
            application/json:
              schema:
                $ref: '#/components/schemas/Readiness'
components:
  schemas:
    Added:
      properties:
        hover_point_id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Hover Point Id
        to_route:
          anyOf:
          - type: integer
          - type: 'null'
          title: To Route
          description: 'null: no UAV could take it (its IoTDs are in unassigned)'
        iotd_ids:
          items:
            anyOf:
            - type: integer
            - type: string
              maxLength: 200
          type: array
          title: Iotd Ids
      type: object
      required:
      - hover_point_id
      - to_route
      - iotd_ids
      title: Added
    AirframeOut:
      properties:
        airframe:
          type: string
          title: Airframe
        uav_type:
          type: string
          title: Uav Type
        depot:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Depot
        sorties:
          items:
            $ref: '#/components/schemas/SortieOut'
          type: array
          title: Sorties
        end_s:
          type: number
          title: End S
          description: its last landing
      type: object
      required:
      - airframe
      - uav_type
      - depot
      - sorties
      - end_s
      title: AirframeOut
      description: 'One drone''s day: its sorties in order.'
    AirspaceOptions:
      properties:
        margin_m:
          type: number
          maximum: 10000.0
          minimum: 0.0
          title: Margin M
          description: the distance every leg and hover point keeps from a no-fly
            zone
          default: 10.0
      additionalProperties: false
      type: object
      title: AirspaceOptions
    AirspaceOut:
      properties:
        given_in:
          type: string
          enum:
          - lonlat
          - metres
          title: Given In
          description: the kind of the zones' `polygon` positions, as the request's
        margin_m:
          type: number
          title: Margin M
        zones:
          items:
            $ref: '#/components/schemas/ZoneOut'
          type: array
          title: Zones
        blocked_legs:
          type: integer
          title: Blocked Legs
          description: legs between hover points and depots whose straight line a
            zone blocks (they bend around it)
      type: object
      required:
      - given_in
      - margin_m
      - zones
      - blocked_legs
      title: AirspaceOut
    AllocationOut:
      properties:
        lat:
          anyOf:
          - type: number
          - type: 'null'
          title: Lat
        lon:
          anyOf:
          - type: number
          - type: 'null'
          title: Lon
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
        x:
          type: number
          title: X
          description: the IoTD's position
        y:
          type: number
          title: Y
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
      - x
      - y
      - charge_s
      - collect_s
      - harvested_j
      title: AllocationOut
    CallbackState:
      properties:
        url:
          type: string
          title: Url
        status:
          type: string
          enum:
          - pending
          - delivered
          - failed
          title: Status
          default: pending
        attempts:
          type: integer
          title: Attempts
          default: 0
        last_error:
          anyOf:
          - type: string
          - type: 'null'
          title: Last Error
        delivered_at:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Delivered At
      type: object
      required:
      - url
      title: CallbackState
    Changes:
      properties:
        disruption_j:
          type: number
          title: Disruption J
          description: the energy each change had to save
        disruption_default:
          type: boolean
          title: Disruption Default
          description: whether disruption_j is the default
        moved:
          items:
            $ref: '#/components/schemas/Moved'
          type: array
          title: Moved
          description: hover points now flown by another route
        added:
          items:
            $ref: '#/components/schemas/Added'
          type: array
          title: Added
          description: new hover points (of new IoTDs)
        joined:
          items:
            $ref: '#/components/schemas/Joined'
          type: array
          title: Joined
          description: new IoTDs served from a kept hover point
        dropped:
          items:
            $ref: '#/components/schemas/Dropped'
          type: array
          title: Dropped
          description: hover points left with no IoTD
        iotds_gone:
          items:
            anyOf:
            - type: integer
            - type: string
              maxLength: 200
          type: array
          title: Iotds Gone
          description: IoTDs of the previous plan not in the request
        reordered_routes:
          items:
            type: integer
          type: array
          title: Reordered Routes
          description: 'routes whose order of kept hover points changed (for a started
            one, or its next stop: each a change)'
        released_from_lost:
          items:
            $ref: '#/components/schemas/Released'
          type: array
          title: Released From Lost
        landed:
          items:
            $ref: '#/components/schemas/FinishedRoute'
          type: array
          title: Landed
        lost:
          items:
            $ref: '#/components/schemas/FinishedRoute'
          type: array
          title: Lost
        new_routes:
          items:
            type: integer
          type: array
          title: New Routes
        idle_routes:
          items:
            type: integer
          type: array
          title: Idle Routes
          description: 'routes of the previous plan that no longer fly: what they
            had went to others or was dropped'
        change_count:
          type: integer
          title: Change Count
          description: moves plus reordered started routes
        energy_j:
          type: number
          title: Energy J
          description: the re-plan's energy from now on
        repaired_energy_j:
          type: number
          title: Repaired Energy J
          description: 'the repaired previous plan''s (previous routes less what is
            gone, plus the cheapest insertion of what is new): the re-plan is never
            worse by energy plus disruption_j per change'
        repaired_change_count:
          type: integer
          title: Repaired Change Count
          description: the repaired plan's changes (a new hover point before a started
            route's next stop is one)
      type: object
      required:
      - disruption_j
      - disruption_default
      - moved
      - added
      - joined
      - dropped
      - iotds_gone
      - reordered_routes
      - released_from_lost
      - landed
      - lost
      - new_routes
      - idle_routes
      - change_count
      - energy_j
      - repaired_energy_j
      - repaired_change_count
      title: Changes
      description: What a re-plan changed from the previous plan, and why (docs/replan.md).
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
    ConstantModel:
      properties:
        kind:
          type: string
          const: constant
          title: Kind
          default: constant
      additionalProperties: false
      type: object
      title: ConstantModel
      description: '`flight_power_w` at airspeed `speed_mps` on every leg, `hover_power_w`
        when hovering

        (the paper''s model, and the default).'
    Depot:
      properties:
        x:
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: -10000000.0
          - type: 'null'
          title: X
          description: metres, with y (or give lat, lon)
        y:
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: -10000000.0
          - type: 'null'
          title: Y
        lat:
          anyOf:
          - type: number
            maximum: 90.0
            minimum: -90.0
            description: WGS84 degrees
          - type: 'null'
          title: Lat
          description: WGS84 degrees, with lon (or give x, y)
        lon:
          anyOf:
          - type: number
            maximum: 180.0
            minimum: -180.0
            description: WGS84 degrees
          - type: 'null'
          title: Lon
        id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Id
      additionalProperties: false
      type: object
      required:
      - id
      title: Depot
    DepotOut:
      properties:
        lat:
          anyOf:
          - type: number
          - type: 'null'
          title: Lat
        lon:
          anyOf:
          - type: number
          - type: 'null'
          title: Lon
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
      type: object
      required:
      - id
      - x
      - y
      title: DepotOut
    Dropped:
      properties:
        hover_point_id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Hover Point Id
        from_route:
          anyOf:
          - type: integer
          - type: 'null'
          title: From Route
        reason:
          type: string
          title: Reason
      type: object
      required:
      - hover_point_id
      - from_route
      - reason
      title: Dropped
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
        x:
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: -10000000.0
          - type: 'null'
          title: X
          description: metres, with y (or give lat, lon)
        y:
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: -10000000.0
          - type: 'null'
          title: Y
        lat:
          anyOf:
          - type: number
            maximum: 90.0
            minimum: -90.0
            description: WGS84 degrees
          - type: 'null'
          title: Lat
          description: WGS84 degrees, with lon (or give x, y)
        lon:
          anyOf:
          - type: number
            maximum: 180.0
            minimum: -180.0
            description: WGS84 degrees
          - type: 'null'
          title: Lon
        id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Id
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
      title: ExplicitHoverPoint
    FinishedRoute:
      properties:
        route:
          type: integer
          title: Route
        served_hover_point_ids:
          items:
            anyOf:
            - type: integer
            - type: string
              maxLength: 200
          type: array
          title: Served Hover Point Ids
      type: object
      required:
      - route
      - served_hover_point_ids
      title: FinishedRoute
    FleetEntry:
      properties:
        id:
          type: string
          maxLength: 100
          minLength: 1
          title: Id
          description: 'the type''s name: routes[].uav_type'
        depot:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          - type: 'null'
          title: Depot
          description: a depot id (of `depots`, or 'depot' for `depot`); may be left
            out when there is one depot
        count:
          type: integer
          maximum: 10000.0
          minimum: 1.0
          title: Count
          description: airframes of this type there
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
            reserve_pct: 0.0
            turnaround_s: 120.0
            power_model:
              kind: constant
            route_cost_wh: 0.0
      additionalProperties: false
      type: object
      required:
      - id
      - count
      title: FleetEntry
      description: '`count` airframes of one UAV type, based at one depot, each flying
        one route.'
    Frame:
      properties:
        kind:
          type: string
          enum:
          - local
          - aeqd
          title: Kind
          description: 'local: the request''s own metres, no geography; aeqd: azimuthal
            equidistant projection of WGS84 centred on origin'
        origin:
          anyOf:
          - $ref: '#/components/schemas/GeoPoint'
          - type: 'null'
          description: the (lat, lon) of the frame's (0, 0)
        crs:
          anyOf:
          - type: string
          - type: 'null'
          title: Crs
          description: the projection as a PROJ string
      type: object
      required:
      - kind
      title: Frame
      description: The metric frame the plan's x, y are in.
    GeoOrigin:
      properties:
        lat:
          type: number
          maximum: 90.0
          minimum: -90.0
          title: Lat
          description: WGS84 degrees
        lon:
          type: number
          maximum: 180.0
          minimum: -180.0
          title: Lon
          description: WGS84 degrees
      additionalProperties: false
      type: object
      required:
      - lat
      - lon
      title: GeoOrigin
    GeoPoint:
      properties:
        lat:
          anyOf:
          - type: number
          - type: 'null'
          title: Lat
        lon:
          anyOf:
          - type: number
          - type: 'null'
          title: Lon
      type: object
      title: GeoPoint
      description: 'WGS84 degrees, on every point of a plan whose request was in lat/lon
        or gave an

        origin (null otherwise).'
    GeojsonRequest:
      additionalProperties: false
      properties:
        plan:
          $ref: '#/components/schemas/Plan'
          description: a plan as POST /v1/plan or a job gives it, with lat/lon
      required:
      - plan
      title: GeojsonRequest
      type: object
    HoverPointOut:
      properties:
        lat:
          anyOf:
          - type: number
          - type: 'null'
          title: Lat
        lon:
          anyOf:
          - type: number
          - type: 'null'
          title: Lon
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
        uav_type:
          anyOf:
          - type: string
          - type: 'null'
          title: Uav Type
          description: the UAV type that serves it (its altitude and transmit power
            set the times below)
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
        served_before:
          type: boolean
          title: Served Before
          description: 'a re-plan: served before it (by a route''s served_hover_point_ids);
            its figures are the previous plan''s'
          default: false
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
            ge: 1
            le: 100000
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
        x:
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: -10000000.0
          - type: 'null'
          title: X
          description: metres, with y (or give lat, lon)
        y:
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: -10000000.0
          - type: 'null'
          title: Y
        lat:
          anyOf:
          - type: number
            maximum: 90.0
            minimum: -90.0
            description: WGS84 degrees
          - type: 'null'
          title: Lat
          description: WGS84 degrees, with lon (or give x, y)
        lon:
          anyOf:
          - type: number
            maximum: 180.0
            minimum: -180.0
            description: WGS84 degrees
          - type: 'null'
          title: Lon
        id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Id
        data_mb:
          type: number
          maximum: 1000000.0
          minimum: 1.0e-06
          title: Data Mb
          description: at least one byte
        priority:
          type: integer
          maximum: 1000000.0
          minimum: -1000000.0
          title: Priority
          description: 'higher first: when the UAVs cannot carry everything, the lowest-priority
            IoTDs are left out first'
          default: 0
      additionalProperties: false
      type: object
      required:
      - id
      - data_mb
      title: Iotd
    JobAccepted:
      properties:
        schema_version:
          type: string
          title: Schema Version
          default: '1.5'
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
        location:
          type: string
          title: Location
          description: 'the job''s URL: GET it for progress and the plan'
      type: object
      required:
      - job_id
      - status
      - location
      title: JobAccepted
    JobList:
      properties:
        jobs:
          items:
            $ref: '#/components/schemas/JobView'
          type: array
          title: Jobs
          description: newest first, without their plans
        next_cursor:
          anyOf:
          - type: string
          - type: 'null'
          title: Next Cursor
          description: 'pass as `cursor` for the next page; none: this is the last'
      type: object
      required:
      - jobs
      title: JobList
    JobView:
      properties:
        schema_version:
          type: string
          title: Schema Version
          default: '1.5'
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
          - type: string
            format: date-time
          - type: 'null'
          title: Created At
          description: RFC 3339
        started_at:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Started At
          description: RFC 3339
        ended_at:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Ended At
          description: RFC 3339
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
          - $ref: '#/components/schemas/Plan'
          - type: 'null'
          description: when succeeded
        reason:
          anyOf:
          - type: string
          - type: 'null'
          title: Reason
          description: when failed or cancelled
        callback:
          anyOf:
          - $ref: '#/components/schemas/CallbackState'
          - type: 'null'
          description: the callback_url's delivery
      type: object
      required:
      - job_id
      - status
      title: JobView
    Joined:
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
      type: object
      required:
      - iotd_id
      - hover_point_id
      title: Joined
    LayoutRequest:
      properties:
        depot:
          anyOf:
          - $ref: '#/components/schemas/Point'
          - type: 'null'
          description: the depot (id 'depot'); default x=500, y=500 when neither depot
            nor depots is given
        depots:
          anyOf:
          - items:
              $ref: '#/components/schemas/Depot'
            type: array
            maxItems: 100
            minItems: 1
          - type: 'null'
          title: Depots
          description: depots with ids, next to or instead of `depot`
        origin:
          anyOf:
          - $ref: '#/components/schemas/GeoOrigin'
          - type: 'null'
          description: 'metre requests: the (lat, lon) of (0, 0); the plan then carries
            lat, lon too'
        fleet:
          anyOf:
          - items:
              $ref: '#/components/schemas/FleetEntry'
            type: array
            maxItems: 100
            minItems: 1
          - type: 'null'
          title: Fleet
          description: UAV types by depot, instead of `uav` and `max_uavs`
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
            reserve_pct: 0.0
            turnaround_s: 120.0
            power_model:
              kind: constant
            route_cost_wh: 0.0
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
            ge: 1
            le: 10000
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
            minimum: 0.01
          - type: 'null'
          title: Time Limit S
          description: 'the whole plan''s deadline, s: choosing hover points, P1 and
            routing together'
        seed:
          type: integer
          maximum: 4294967295.0
          minimum: 0.0
          title: Seed
          default: 0
        callback_url:
          anyOf:
          - type: string
            maxLength: 2000
            pattern: ^https?://
          - type: 'null'
          title: Callback Url
          description: 'quality jobs: POST the job view here when it ends (signed;
            see Callbacks in docs/service.md); a fast answer has none'
        start_time:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Start Time
          description: 'take-off time (RFC 3339, with its offset): every step of the
            plan then carries arrival_time and departure_time'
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
        no_fly_zones:
          anyOf:
          - items:
              $ref: '#/components/schemas/NoFlyZone'
            type: array
          - $ref: '#/components/schemas/ZoneFeatureCollection'
          - type: 'null'
          title: No Fly Zones
          description: 'airspace no leg or hover point may enter (with airspace.margin_m):
            a list of zones, or a GeoJSON FeatureCollection of Polygon / MultiPolygon
            features (properties id, floor_m, ceiling_m)'
        airspace:
          $ref: '#/components/schemas/AirspaceOptions'
          default:
            margin_m: 10.0
        wind:
          anyOf:
          - $ref: '#/components/schemas/Wind'
          - type: 'null'
          description: 'the wind the UAVs fly in: {speed_mps, from_deg}, {u_mps, v_mps}
            or a field {points}; none: still air (docs/wind.md). A re-plan may give
            a new one'
        previous_plan:
          anyOf:
          - $ref: '#/components/schemas/Plan'
          - type: 'null'
          description: 'a re-plan: the plan being flown, as this service returned
            it (any schema_version 1.x); the body''s IoTDs and fleet are the layout
            as it is now (docs/replan.md)'
        fleet_state:
          anyOf:
          - items:
              $ref: '#/components/schemas/RouteState'
            type: array
            maxItems: 10000
          - type: 'null'
          title: Fleet State
          description: 'a re-plan: one entry per started route of previous_plan (routes
            without one have not started)'
        replan:
          anyOf:
          - $ref: '#/components/schemas/ReplanOptions'
          - type: 'null'
        objective:
          type: string
          enum:
          - energy
          - makespan
          title: Objective
          description: 'energy: the least total energy, the routes then scheduled
            onto the airframes; makespan: the earliest time the last airframe lands,
            energy second (see uav.airframes)'
          default: energy
        makespan_limit_s:
          anyOf:
          - type: number
            maximum: 10000000.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Makespan Limit S
          description: 'the mission must end by then, s from the start: over it, the
            energy objective says so (violation makespan_limit), the makespan objective
            leaves IoTDs out (unassigned, code makespan_limit)'
        makespan_tolerance_pct:
          type: number
          maximum: 50.0
          minimum: 0.0
          title: Makespan Tolerance Pct
          description: 'the makespan objective: its energy phase may lengthen the
            best makespan found by up to this many percent to save energy (0: strictly
            the makespan first, energy second); makespan_limit_s still holds'
          default: 3.0
      additionalProperties: false
      type: object
      required:
      - iotds
      title: LayoutRequest
      description: The body of POST /plan and the input of `uavwpt plan`.
    MissionRequest:
      additionalProperties: false
      properties:
        plan:
          allOf:
          - $ref: '#/components/schemas/Plan'
          - properties:
              routes:
                minItems: 1
          description: 'a plan as POST /v1/plan or a job gives it, with lat/lon; a
            route flown by `uav`, its start and hover steps with lat/lon (format fence:
            the zones'' lat/lon)'
        uav:
          anyOf:
          - type: integer
          - type: 'null'
          default: null
          description: the `uav` of the route to fly (or give `airframe` and `sortie`)
          title: Uav
        format:
          default: wpl
          description: 'wpl: a QGC WPL 110 waypoint file (text/plain); qgc: a QGroundControl
            .plan (JSON), the no-fly zones that apply in its geoFence; fence: those
            zones as a QGC WPL 110 file of fence items (MAV_CMD_NAV_FENCE_POLYGON_VERTEX_EXCLUSION,
            text/plain; no items without zones)'
          enum:
          - wpl
          - qgc
          - fence
          title: Format
          type: string
        airframe:
          anyOf:
          - maxLength: 200
            type: string
          - type: 'null'
          default: null
          description: 'instead of `uav`: the airframe flying the route (routes[].airframe),
            with `sortie`'
          title: Airframe
        sortie:
          default: 1
          description: 'with `airframe`: its sortie, 1, 2, ...'
          minimum: 1
          title: Sortie
          type: integer
      required:
      - plan
      title: MissionRequest
      type: object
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
    Moved:
      properties:
        hover_point_id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Hover Point Id
        from_route:
          type: integer
          title: From Route
        to_route:
          type: integer
          title: To Route
      type: object
      required:
      - hover_point_id
      - from_route
      - to_route
      title: Moved
    MultiPolygonGeometry:
      properties:
        type:
          type: string
          const: MultiPolygon
          title: Type
        coordinates:
          items:
            items:
              items:
                items:
                  type: number
                  maximum: 10000000.0
                  minimum: -10000000.0
                type: array
                maxItems: 3
                minItems: 2
              type: array
            type: array
            minItems: 1
          type: array
          minItems: 1
          title: Coordinates
      type: object
      required:
      - type
      - coordinates
      title: MultiPolygonGeometry
    NoFlyZone:
      properties:
        id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Id
        polygon:
          oneOf:
          - $ref: '#/components/schemas/PolygonGeometry'
          - $ref: '#/components/schemas/MultiPolygonGeometry'
          title: Polygon
          description: 'GeoJSON Polygon or MultiPolygon: [lon, lat] in a lat/lon request,
            [x, y] metres in a metre request'
          discriminator:
            propertyName: type
            mapping:
              MultiPolygon: '#/components/schemas/MultiPolygonGeometry'
              Polygon: '#/components/schemas/PolygonGeometry'
        floor_m:
          type: number
          maximum: 100000.0
          minimum: 0.0
          title: Floor M
          default: 0.0
        ceiling_m:
          anyOf:
          - type: number
            maximum: 100000.0
            minimum: 0.0
          - type: 'null'
          title: Ceiling M
          description: 'none: unlimited'
      additionalProperties: false
      type: object
      required:
      - id
      - polygon
      title: NoFlyZone
      description: 'Airspace no route may enter, for UAV types whose altitude lies
        in [floor_m,

        ceiling_m].'
    Plan:
      properties:
        schema_version:
          type: string
          title: Schema Version
          description: 'the plan JSON''s version: a minor step adds fields, a major
            one changes or removes'
          default: '1.5'
        depots:
          items:
            $ref: '#/components/schemas/DepotOut'
          type: array
          title: Depots
          description: every depot of the request (one, 'depot', without `depots`)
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
        airspace:
          anyOf:
          - $ref: '#/components/schemas/AirspaceOut'
          - type: 'null'
          description: the no-fly zones and margin the plan keeps clear of; null without
            zones
        changes:
          anyOf:
          - $ref: '#/components/schemas/Changes'
          - type: 'null'
          description: 'a re-plan: what changed from previous_plan; null for a plan
            from scratch'
        schedule:
          anyOf:
          - items:
              $ref: '#/components/schemas/AirframeOut'
            type: array
          - type: 'null'
          title: Schedule
          description: per airframe its sorties in order (one each without uav.airframes)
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
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: -10000000.0
          - type: 'null'
          title: X
          description: metres, with y (or give lat, lon)
        y:
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: -10000000.0
          - type: 'null'
          title: Y
        lat:
          anyOf:
          - type: number
            maximum: 90.0
            minimum: -90.0
            description: WGS84 degrees
          - type: 'null'
          title: Lat
          description: WGS84 degrees, with lon (or give x, y)
        lon:
          anyOf:
          - type: number
            maximum: 180.0
            minimum: -180.0
            description: WGS84 degrees
          - type: 'null'
          title: Lon
      additionalProperties: false
      type: object
      title: Point
    PolygonGeometry:
      properties:
        type:
          type: string
          const: Polygon
          title: Type
        coordinates:
          items:
            items:
              items:
                type: number
                maximum: 10000000.0
                minimum: -10000000.0
              type: array
              maxItems: 3
              minItems: 2
            type: array
          type: array
          minItems: 1
          title: Coordinates
      type: object
      required:
      - type
      - coordinates
      title: PolygonGeometry
    Position:
      properties:
        x:
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: -10000000.0
          - type: 'null'
          title: X
          description: metres, with y (or give lat, lon)
        y:
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: -10000000.0
          - type: 'null'
          title: Y
        lat:
          anyOf:
          - type: number
            maximum: 90.0
            minimum: -90.0
            description: WGS84 degrees
          - type: 'null'
          title: Lat
          description: WGS84 degrees, with lon (or give x, y)
        lon:
          anyOf:
          - type: number
            maximum: 180.0
            minimum: -180.0
            description: WGS84 degrees
          - type: 'null'
          title: Lon
      additionalProperties: false
      type: object
      title: Position
      description: 'Where a UAV is: x, y in the previous plan''s metres, or lat, lon
        (WGS84) when the

        layout is in lat/lon or gives an origin.'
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
          enum:
          - invalid_layout
          - too_many_iotds
          - too_much_work
          - body_too_large
          - unauthorized
          - job_not_found
          - job_finished
          - idempotency_conflict
          - invalid_cursor
          - callback_not_allowed
          - not_geographic
          - unknown_route
          - invalid_zone
          - depot_in_no_fly_zone
          - too_many_zone_vertices
          - invalid_previous_plan
          - rate_limited
          - overloaded
          - queue_unavailable
          - registry_unavailable
          - not_found
          - method_not_allowed
          - internal_error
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
      description: An error, as RFC 9457 problem details with a stable `code`.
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
          description: seconds since the job started
        hover_points:
          anyOf:
          - type: integer
          - type: 'null'
          title: Hover Points
        updated_at:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Updated At
          description: RFC 3339
      type: object
      title: Progress
    QgcFence:
      properties:
        version:
          type: integer
          title: Version
          default: 2
        polygons:
          items:
            $ref: '#/components/schemas/QgcFencePolygon'
          type: array
          title: Polygons
          default: []
        circles:
          items:
            additionalProperties: true
            type: object
          type: array
          title: Circles
          default: []
      type: object
      title: QgcFence
    QgcFencePolygon:
      properties:
        inclusion:
          type: boolean
          title: Inclusion
          description: 'false: the vehicle must stay out of it'
          default: false
        polygon:
          items:
            items:
              type: number
            type: array
          type: array
          minItems: 3
          title: Polygon
          description: '[lat, lon] vertices'
        version:
          type: integer
          title: Version
          default: 1
      type: object
      required:
      - polygon
      title: QgcFencePolygon
      description: 'A fence polygon: its vertices [lat, lon] (QGC''s order), the ring
        not closed.'
    QgcMission:
      properties:
        version:
          type: integer
          title: Version
          default: 2
        firmwareType:
          type: integer
          title: Firmwaretype
          description: MAV_AUTOPILOT
        vehicleType:
          type: integer
          title: Vehicletype
          description: MAV_TYPE
        globalPlanAltitudeMode:
          type: integer
          title: Globalplanaltitudemode
          description: '1: relative to home'
          default: 1
        cruiseSpeed:
          type: number
          title: Cruisespeed
          description: m/s, QGC's time estimates
        hoverSpeed:
          type: number
          title: Hoverspeed
          description: m/s, QGC's time estimates
        plannedHomePosition:
          items:
            type: number
          type: array
          maxItems: 3
          minItems: 3
          title: Plannedhomeposition
          description: '[lat, lon, altitude AMSL]'
        items:
          items:
            anyOf:
            - $ref: '#/components/schemas/QgcPositionItem'
            - $ref: '#/components/schemas/QgcSimpleItem'
          type: array
          title: Items
      type: object
      required:
      - firmwareType
      - vehicleType
      - cruiseSpeed
      - hoverSpeed
      - plannedHomePosition
      - items
      title: QgcMission
    QgcPlan:
      properties:
        fileType:
          type: string
          const: Plan
          title: Filetype
          default: Plan
        version:
          type: integer
          title: Version
          default: 1
        groundStation:
          type: string
          title: Groundstation
          default: QGroundControl
        mission:
          $ref: '#/components/schemas/QgcMission'
        geoFence:
          $ref: '#/components/schemas/QgcFence'
          default:
            version: 2
            polygons: []
            circles: []
        rallyPoints:
          $ref: '#/components/schemas/QgcRallyPoints'
          default:
            version: 2
            points: []
      type: object
      required:
      - mission
      title: QgcPlan
      description: A QGroundControl .plan file.
    QgcPositionItem:
      properties:
        type:
          type: string
          const: SimpleItem
          title: Type
          default: SimpleItem
        command:
          type: integer
          title: Command
          description: MAV_CMD
        frame:
          type: integer
          title: Frame
          description: MAV_FRAME
        params:
          items:
            anyOf:
            - type: number
            - type: 'null'
          type: array
          maxItems: 7
          minItems: 7
          title: Params
          description: 'param1..7; null is NaN (e.g. yaw: the autopilot''s own)'
        autoContinue:
          type: boolean
          title: Autocontinue
          default: true
        doJumpId:
          type: integer
          title: Dojumpid
          description: 1, 2, ... in mission order
        AMSLAltAboveTerrain:
          type: 'null'
          title: Amslaltaboveterrain
        Altitude:
          type: number
          title: Altitude
          description: above home (AltitudeMode 1)
        AltitudeMode:
          type: integer
          title: Altitudemode
          description: '1: relative to home'
          default: 1
      type: object
      required:
      - command
      - frame
      - params
      - doJumpId
      - Altitude
      title: QgcPositionItem
      description: 'A mission item at a position: params 5..7 are lat, lon, altitude.'
    QgcRallyPoints:
      properties:
        version:
          type: integer
          title: Version
          default: 2
        points:
          items:
            items:
              type: number
            type: array
          type: array
          title: Points
          default: []
      type: object
      title: QgcRallyPoints
    QgcSimpleItem:
      properties:
        type:
          type: string
          const: SimpleItem
          title: Type
          default: SimpleItem
        command:
          type: integer
          title: Command
          description: MAV_CMD
        frame:
          type: integer
          title: Frame
          description: MAV_FRAME
        params:
          items:
            anyOf:
            - type: number
            - type: 'null'
          type: array
          maxItems: 7
          minItems: 7
          title: Params
          description: 'param1..7; null is NaN (e.g. yaw: the autopilot''s own)'
        autoContinue:
          type: boolean
          title: Autocontinue
          default: true
        doJumpId:
          type: integer
          title: Dojumpid
          description: 1, 2, ... in mission order
      type: object
      required:
      - command
      - frame
      - params
      - doJumpId
      title: QgcSimpleItem
      description: A mission item without a position (e.g. return to launch).
    Readiness:
      properties:
        status:
          type: string
          enum:
          - ready
          - not ready
          title: Status
        checks:
          additionalProperties:
            type: string
          type: object
          title: Checks
          description: 'registry, queue: ok or why not; queue_backend: redis or local'
      type: object
      required:
      - status
      - checks
      title: Readiness
    Released:
      properties:
        hover_point_id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Hover Point Id
        from_route:
          type: integer
          title: From Route
          description: the lost UAV's route
        to_route:
          anyOf:
          - type: integer
          - type: 'null'
          title: To Route
        iotd_ids:
          items:
            anyOf:
            - type: integer
            - type: string
              maxLength: 200
          type: array
          title: Iotd Ids
        data_lost:
          type: boolean
          title: Data Lost
          description: 'it had been served: the data collected there went with the
            UAV, so its IoTDs are served again (code data_lost when no UAV can)'
      type: object
      required:
      - hover_point_id
      - from_route
      - to_route
      - iotd_ids
      - data_lost
      title: Released
    ReplanOptions:
      properties:
        disruption_j:
          anyOf:
          - type: number
            maximum: 1000000000.0
            minimum: 0.0
          - type: 'null'
          title: Disruption J
          description: 'the energy a change must save to be made: moving a hover point
            to another UAV, or changing the order (or the next stop) of a started
            route; default: 1% of the previous plan''s mean route energy (docs/replan.md)'
      additionalProperties: false
      type: object
      title: ReplanOptions
    RotaryWingModel:
      properties:
        kind:
          type: string
          const: rotary_wing
          title: Kind
        blade_profile_w:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Blade Profile W
          description: P0, blade profile power, W
          default: 79.86
        induced_w:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Induced W
          description: Pi, induced power in hover, W
          default: 88.63
        tip_speed_mps:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Tip Speed Mps
          description: U, rotor blade tip speed
          default: 120.0
        mean_induced_velocity_mps:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Mean Induced Velocity Mps
          description: v0, mean rotor induced velocity in hover
          default: 4.03
        fuselage_drag_ratio:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Fuselage Drag Ratio
          description: d0
          default: 0.6
        air_density:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Air Density
          description: rho, kg/m^3
          default: 1.225
        rotor_solidity:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Rotor Solidity
          description: s
          default: 0.05
        rotor_disc_area_m2:
          type: number
          maximum: 1000000.0
          exclusiveMinimum: 0.0
          title: Rotor Disc Area M2
          description: A, m^2
          default: 0.503
        min_airspeed_mps:
          type: number
          maximum: 500.0
          minimum: 0.0
          title: Min Airspeed Mps
          description: the slowest airspeed a leg is flown at
          default: 0.0
        max_airspeed_mps:
          type: number
          maximum: 500.0
          exclusiveMinimum: 0.0
          title: Max Airspeed Mps
          description: the fastest airspeed a leg is flown at
          default: 30.0
      additionalProperties: false
      type: object
      required:
      - kind
      title: RotaryWingModel
      description: 'Zeng, Xu, Zhang 2019, eq. 12, with the defaults of its table;
        each leg flies the

        airspeed in [min_airspeed_mps, max_airspeed_mps] that costs the least per
        metre.'
    RouteOut:
      properties:
        uav:
          type: integer
          title: Uav
        uav_type:
          type: string
          title: Uav Type
          description: 'the fleet type flying it (''default'': the request''s `uav`)'
          default: default
        depot:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Depot
          description: 'the depot it starts and ends at (''depot'': the request''s
            `depot`)'
          default: depot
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
        duration_s:
          type: number
          title: Duration S
          description: 'take-off to landing: flight plus every hover'
        data_mb:
          type: number
          title: Data Mb
        energy_j:
          $ref: '#/components/schemas/EnergyParts'
        battery_used:
          type: number
          title: Battery Used
          description: total energy / battery, 0..1 when feasible
        reserve_j:
          type: number
          title: Reserve J
          description: 'the battery the route must not use: its type''s battery x
            reserve_pct / 100 (steps[].battery_left_j stays at or above it)'
          default: 0.0
        steps:
          items:
            $ref: '#/components/schemas/Step'
          type: array
          title: Steps
          description: start, one hover per hover point, end
        status:
          type: string
          enum:
          - planned
          - flying
          title: Status
          description: 'flying (a re-plan): in the air; its steps start where it is,
            at the re-plan''s time'
          default: planned
        served_hover_point_ids:
          items:
            anyOf:
            - type: integer
            - type: string
              maxLength: 200
          type: array
          title: Served Hover Point Ids
          description: 'a re-plan: the hover points it served before it'
        end_shift_s:
          anyOf:
          - type: number
          - type: 'null'
          title: End Shift S
          description: 'a re-plan: how much later (+) or sooner (-) it lands than
            the previous plan had it, counted from where the UAV is now'
        airframe:
          anyOf:
          - type: string
          - type: 'null'
          title: Airframe
          description: the drone flying it, '<uav_type>-<n>' (one a route when uav.airframes
            is not given)
        sortie:
          anyOf:
          - type: integer
          - type: 'null'
          title: Sortie
          description: its place among its airframe's sorties, 1, 2, ...; steps[].arrival_s
            count from the mission's start
      type: object
      required:
      - uav
      - hover_point_ids
      - length_m
      - flight_s
      - duration_s
      - data_mb
      - energy_j
      - battery_used
      - steps
      title: RouteOut
    RouteState:
      properties:
        route:
          type: integer
          minimum: 0.0
          title: Route
          description: the previous plan's routes[].uav
        status:
          type: string
          enum:
          - flying
          - landed
          - lost
          title: Status
          description: 'flying: in the air at `position`; landed: back at its depot,
            done (what it did not serve is planned again); lost: gone (what it had
            not served is released, what it had collected is lost and planned again)'
        position:
          anyOf:
          - $ref: '#/components/schemas/Position'
          - type: 'null'
          description: 'flying: where the UAV is now'
        battery_left_wh:
          anyOf:
          - type: number
            maximum: 1000000.0
            minimum: 0.0
          - type: 'null'
          title: Battery Left Wh
          description: 'flying: the charge left in its pack'
        data_mb:
          type: number
          maximum: 1000000000.0
          minimum: 0.0
          title: Data Mb
          description: 'flying: the data on board'
          default: 0.0
        done:
          items:
            anyOf:
            - type: integer
            - type: string
              maxLength: 200
          type: array
          title: Done
          description: the hover points it has served (their IoTDs charged and their
            data on board)
      additionalProperties: false
      type: object
      required:
      - route
      - status
      title: RouteState
      description: A started route of the previous plan, as it is now.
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
    SortieOut:
      properties:
        sortie:
          type: integer
          title: Sortie
          description: 1, 2, ... on this airframe
        uav:
          type: integer
          title: Uav
          description: the route's `uav`
        pack:
          type: integer
          title: Pack
          description: the pack it flies on, 1, 2, ... of its type
        start_s:
          type: number
          title: Start S
          description: take-off, s from the mission's start
        end_s:
          type: number
          title: End S
          description: landing
        start_time:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Start Time
          description: RFC 3339, with start_time
        end_time:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: End Time
      type: object
      required:
      - sortie
      - uav
      - pack
      - start_s
      - end_s
      title: SortieOut
      description: 'One sortie of an airframe: a route, flown from start_s to end_s
        on one pack.'
    Step:
      properties:
        lat:
          anyOf:
          - type: number
          - type: 'null'
          title: Lat
        lon:
          anyOf:
          - type: number
          - type: 'null'
          title: Lon
        type:
          type: string
          enum:
          - start
          - hover
          - via
          - end
          title: Type
          description: 'via: a bend of a leg around a no-fly zone (no hold)'
        hover_point_id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          - type: 'null'
          title: Hover Point Id
          description: for hover steps
        x:
          type: number
          title: X
        y:
          type: number
          title: Y
        altitude_m:
          type: number
          title: Altitude M
          description: 0 at the depot, the flight altitude at hovers
        arrival_s:
          type: number
          title: Arrival S
        departure_s:
          type: number
          title: Departure S
          description: 'hover: arrival + charge_s + collect_s'
        distance_m:
          type: number
          title: Distance M
          description: flown so far
        energy_used_j:
          type: number
          title: Energy Used J
          description: flight and hover energy spent so far
        battery_left_j:
          type: number
          title: Battery Left J
        data_mb:
          type: number
          title: Data Mb
          description: data on board
        airspeed_mps:
          anyOf:
          - type: number
          - type: 'null'
          title: Airspeed Mps
          description: 'the leg that leaves this step: its airspeed (mean over its
            time)'
        ground_speed_mps:
          anyOf:
          - type: number
          - type: 'null'
          title: Ground Speed Mps
          description: 'the leg that leaves this step: its length over its time'
        heading_deg:
          anyOf:
          - type: number
          - type: 'null'
          title: Heading Deg
          description: 'the leg that leaves this step: the nose''s direction, degrees
            clockwise from north, crabbed into the wind'
        arrival_time:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Arrival Time
          description: RFC 3339, when the request gives start_time
        departure_time:
          anyOf:
          - type: string
            format: date-time
          - type: 'null'
          title: Departure Time
      type: object
      required:
      - type
      - x
      - y
      - altitude_m
      - arrival_s
      - departure_s
      - distance_m
      - energy_used_j
      - battery_left_j
      - data_mb
      title: Step
      description: 'One stop of a route''s timeline. Times are seconds from take-off;
        the cumulative

        figures are as the UAV leaves the stop (at the end: as it lands).'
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
        frame:
          $ref: '#/components/schemas/Frame'
          default:
            kind: local
        makespan_s:
          anyOf:
          - type: number
          - type: 'null'
          title: Makespan S
          description: when the last airframe lands, s from the mission's start
        makespan_bound_s:
          anyOf:
          - type: number
          - type: 'null'
          title: Makespan Bound S
          description: 'a lower bound on the makespan of these sorties: per type,
            max(longest sortie, (sum of sorties + turnarounds) / airframes)'
        packs_used:
          anyOf:
          - type: integer
          - type: 'null'
          title: Packs Used
          description: distinct packs the schedule flies (a recharged pack counts
            once)
        wind:
          anyOf:
          - $ref: '#/components/schemas/Wind'
          - type: 'null'
          description: the wind the plan was made for, as the request gave it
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
    TableModel:
      properties:
        kind:
          type: string
          const: table
          title: Kind
        airspeed_mps:
          items:
            type: number
            maximum: 500.0
            minimum: 0.0
          type: array
          maxItems: 1000
          minItems: 2
          title: Airspeed Mps
        power_w:
          items:
            type: number
            maximum: 1000000.0
            exclusiveMinimum: 0.0
          type: array
          maxItems: 1000
          minItems: 2
          title: Power W
      additionalProperties: false
      type: object
      required:
      - kind
      - airspeed_mps
      - power_w
      title: TableModel
      description: 'A measured power curve: power_w[i] at airspeed_mps[i], from airspeed
        0 (the hover

        power) strictly increasing, interpolated monotonically (PCHIP).'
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
        reserve_pct:
          type: number
          exclusiveMaximum: 100.0
          minimum: 0.0
          title: Reserve Pct
          description: 'the share of the battery a route must not use (landing reserve);
            0: the paper''s full battery'
          default: 0.0
        airframes:
          anyOf:
          - type: integer
            maximum: 10000.0
            minimum: 1.0
          - type: 'null'
          title: Airframes
          description: 'drones of this type, each flying its sorties one after another;
            none: one route a drone (as many as routes)'
        turnaround_s:
          type: number
          maximum: 86400.0
          minimum: 0.0
          title: Turnaround S
          description: 'between two sorties of one airframe: landing, pack swap and
            take-off at the depot, s'
          default: 120.0
        packs:
          anyOf:
          - type: integer
            maximum: 100000.0
            minimum: 1.0
          - type: 'null'
          title: Packs
          description: 'charged batteries on hand for the mission, each sortie takes
            one; none: unlimited'
        recharge_s:
          anyOf:
          - type: number
            maximum: 864000.0
            minimum: 0.0
          - type: 'null'
          title: Recharge S
          description: 'time to recharge a pack at the depot after it lands, s; none:
            packs are not recharged during the mission'
        power_model:
          oneOf:
          - $ref: '#/components/schemas/ConstantModel'
          - $ref: '#/components/schemas/RotaryWingModel'
          - $ref: '#/components/schemas/TableModel'
          title: Power Model
          description: 'flight power against airspeed: constant (flight_power_w at
            speed_mps, the default), rotary_wing or a measured table (docs/wind.md)'
          discriminator:
            propertyName: kind
            mapping:
              constant: '#/components/schemas/ConstantModel'
              rotary_wing: '#/components/schemas/RotaryWingModel'
              table: '#/components/schemas/TableModel'
        max_wind_mps:
          anyOf:
          - type: number
            maximum: 100.0
            exclusiveMinimum: 0.0
          - type: 'null'
          title: Max Wind Mps
          description: 'the strongest wind this type flies in; above it its work is
            unassigned (code wind_limit); none: no limit'
        route_cost_wh:
          type: number
          maximum: 1000000.0
          minimum: 0.0
          title: Route Cost Wh
          description: 'a fixed cost per route of this type, Wh, that the search adds
            to the energy (fewer routes for a larger one); 0: the least energy'
          default: 0.0
      additionalProperties: false
      type: object
      title: UavParams
      description: 'A UAV as the API names it; energies in Wh, data in MB, SI otherwise.
        The bounds keep

        the arithmetic finite; they are far outside any real UAV.'
    Unassigned:
      properties:
        lat:
          anyOf:
          - type: number
          - type: 'null'
          title: Lat
        lon:
          anyOf:
          - type: number
          - type: 'null'
          title: Lon
        id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          title: Id
          description: the IoTD's id
        x:
          anyOf:
          - type: number
          - type: 'null'
          title: X
          description: the IoTD's position
        y:
          anyOf:
          - type: number
          - type: 'null'
          title: Y
        code:
          type: string
          enum:
          - storage_exceeded_alone
          - battery_exceeded_alone
          - unreachable
          - uav_limit
          - in_no_fly_zone
          - data_lost
          - makespan_limit
          - wind_limit
          title: Code
          description: why, as a stable code (docs/codes.md)
        reason:
          type: string
          title: Reason
          description: why, in words
        hover_point_id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          - type: 'null'
          title: Hover Point Id
          description: the hover point left out with it, when the whole hover point
            found no UAV
      type: object
      required:
      - id
      - code
      - reason
      title: Unassigned
      description: An IoTD the plan does not serve.
    Violation:
      properties:
        kind:
          type: string
          enum:
          - battery
          - storage
          - too_many_uavs
          - iotd_unserved
          - charge_too_short
          - hover_visited_twice
          - hover_not_visited
          - unknown_hover
          - makespan_limit
          - schedule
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
    Wind:
      properties:
        speed_mps:
          anyOf:
          - type: number
            maximum: 100.0
            minimum: 0.0
          - type: 'null'
          title: Speed Mps
          description: m/s
        from_deg:
          anyOf:
          - type: number
            exclusiveMaximum: 360.0
            minimum: 0.0
          - type: 'null'
          title: From Deg
          description: where it blows from, degrees clockwise from true north
        u_mps:
          anyOf:
          - type: number
            maximum: 100.0
            minimum: -100.0
          - type: 'null'
          title: U Mps
          description: towards the east, m/s
        v_mps:
          anyOf:
          - type: number
            maximum: 100.0
            minimum: -100.0
          - type: 'null'
          title: V Mps
          description: towards the north, m/s
        points:
          anyOf:
          - items:
              $ref: '#/components/schemas/WindPoint'
            type: array
            maxItems: 10000
            minItems: 3
          - type: 'null'
          title: Points
          description: 'a wind field: at least 3 points, each at its own place'
      additionalProperties: false
      type: object
      title: Wind
      description: 'One of three forms: {speed_mps, from_deg} (meteorological: where
        it blows from,

        degrees clockwise from true north), {u_mps, v_mps} (towards the east and the
        north), or

        {points: [...]} (a field, linear over the points'' Delaunay triangulation,
        the nearest

        point''s wind outside it).'
    WindPoint:
      properties:
        x:
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: -10000000.0
          - type: 'null'
          title: X
          description: metres, with y (or give lat, lon)
        y:
          anyOf:
          - type: number
            maximum: 10000000.0
            minimum: -10000000.0
          - type: 'null'
          title: Y
        lat:
          anyOf:
          - type: number
            maximum: 90.0
            minimum: -90.0
            description: WGS84 degrees
          - type: 'null'
          title: Lat
          description: WGS84 degrees, with lon (or give x, y)
        lon:
          anyOf:
          - type: number
            maximum: 180.0
            minimum: -180.0
            description: WGS84 degrees
          - type: 'null'
          title: Lon
        u_mps:
          type: number
          maximum: 100.0
          minimum: -100.0
          title: U Mps
        v_mps:
          type: number
          maximum: 100.0
          minimum: -100.0
          title: V Mps
      additionalProperties: false
      type: object
      required:
      - u_mps
      - v_mps
      title: WindPoint
      description: 'A measured or forecast wind at a point: (u, v) towards the east
        and the north, m/s.'
    ZoneFeature:
      properties:
        type:
          type: string
          const: Feature
          title: Type
        id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          - type: 'null'
          title: Id
        geometry:
          oneOf:
          - $ref: '#/components/schemas/PolygonGeometry'
          - $ref: '#/components/schemas/MultiPolygonGeometry'
          title: Geometry
          discriminator:
            propertyName: type
            mapping:
              MultiPolygon: '#/components/schemas/MultiPolygonGeometry'
              Polygon: '#/components/schemas/PolygonGeometry'
        properties:
          anyOf:
          - $ref: '#/components/schemas/ZoneProperties'
          - type: 'null'
      type: object
      required:
      - type
      - geometry
      title: ZoneFeature
    ZoneFeatureCollection:
      properties:
        type:
          type: string
          const: FeatureCollection
          title: Type
        features:
          items:
            $ref: '#/components/schemas/ZoneFeature'
          type: array
          title: Features
      type: object
      required:
      - type
      - features
      title: ZoneFeatureCollection
      description: The schema of `no_fly_zones` given as GeoJSON (read by `features_as_zones`).
    ZoneOut:
      properties:
        id:
          anyOf:
          - type: integer
          - type: string
          title: Id
        floor_m:
          type: number
          title: Floor M
        ceiling_m:
          anyOf:
          - type: number
          - type: 'null'
          title: Ceiling M
        applies:
          type: boolean
          title: Applies
          description: whether it applies to a UAV type of the fleet (its altitude
            within floor_m..ceiling_m); the legs avoid it when so
        polygon:
          oneOf:
          - $ref: '#/components/schemas/PolygonGeometry'
          - $ref: '#/components/schemas/MultiPolygonGeometry'
          title: Polygon
          description: the request's GeoJSON geometry, as given
          discriminator:
            propertyName: type
            mapping:
              MultiPolygon: '#/components/schemas/MultiPolygonGeometry'
              Polygon: '#/components/schemas/PolygonGeometry'
        xy:
          items:
            items:
              items:
                items:
                  type: number
                type: array
              type: array
              minItems: 4
            type: array
          type: array
          title: Xy
          description: 'the zone in the plan''s frame, metres: polygons, their rings
            (closed), [x, y]'
      type: object
      required:
      - id
      - floor_m
      - ceiling_m
      - applies
      - polygon
      - xy
      title: ZoneOut
      description: A no-fly zone of the request, as the plan was made around it.
    ZoneProperties:
      properties:
        id:
          anyOf:
          - type: integer
          - type: string
            maxLength: 200
          - type: 'null'
          title: Id
        floor_m:
          anyOf:
          - type: number
            maximum: 100000.0
            minimum: 0.0
          - type: 'null'
          title: Floor M
        ceiling_m:
          anyOf:
          - type: number
            maximum: 100000.0
            minimum: 0.0
          - type: 'null'
          title: Ceiling M
      type: object
      title: ZoneProperties
  securitySchemes:
    HTTPBearer:
      type: http
      description: an API key, when the service has them (UAVWPT_API_KEYS)
      scheme: bearer
